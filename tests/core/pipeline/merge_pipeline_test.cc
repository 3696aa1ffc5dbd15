// The merge pipeline on a real SQLite store, without gRPC: two simulated walks of the test
// world's lab merged one after the other, as exomapd's merge worker drives it (merge, commit
// the outcome, hand it back). What a user would notice: the first walk makes version 1 and
// trains the vocabulary, the second links to it, any failure leaves the head as it was, and
// a pipeline reloaded from the store merges exactly as one that never stopped.

#include "core/pipeline/merge_pipeline.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>

#include "core/change/change_detection.h"
#include "tests/core/merge/merge_test_world.h"

namespace exomap::core::pipeline {
namespace {

namespace mt = merge::testing;

class MergePipelineTest : public ::testing::Test {
 protected:
  // The two walks are simulated once into a template store; each test gets a copy.
  static void SetUpTestSuite() {
    const sim::World world = sim::testing::TestWorld();
    auto renderer = sim::Renderer::Create(world);
    ASSERT_TRUE(renderer.ok()) << renderer.status().ToString();
    auto store = mt::OpenTempStore("pipeline_template");
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    template_ = store->release();
    SessionStore* st = template_->store.get();
    auto a = mt::SimulateAndStore(world, **renderer, mt::LabWalk(0), 31, "walk a", st);
    ASSERT_TRUE(a.ok()) << a.status().ToString();
    auto b = mt::SimulateAndStore(world, **renderer, mt::LabWalk(1), 32, "walk b", st);
    ASSERT_TRUE(b.ok()) << b.status().ToString();
    auto c = mt::SimulateAndStore(world, **renderer, mt::LabWalk(2), 33, "walk c", st);
    ASSERT_TRUE(c.ok()) << c.status().ToString();
    first_ = new std::string(a->session.header.id);
    second_ = new std::string(b->session.header.id);
    third_ = new std::string(c->session.header.id);
    template_->store.reset();  // closed: the file holds everything
  }
  static void TearDownTestSuite() {
    delete template_;
    delete first_;
    delete second_;
    delete third_;
  }

  void SetUp() override {
    ASSERT_NE(first_, nullptr);
    store_ = std::make_unique<mt::TempStore>();
    store_->path = template_->path.string() + ".copy";
    std::filesystem::copy_file(template_->path, store_->path,
                               std::filesystem::copy_options::overwrite_existing);
    auto opened = storage::SqliteStore::Open(store_->path);
    ASSERT_TRUE(opened.ok()) << opened.status().ToString();
    store_->store = std::move(opened).value();
  }

  SessionStore* sessions() { return store_->store.get(); }
  MapStore* maps() { return store_->store.get(); }

  // A pipeline on `store` (the test's own when null); `active` newest sessions may move.
  std::unique_ptr<MergePipeline> NewPipeline(mt::TempStore* store = nullptr, int active = 0,
                                             bool settled_in_memory = false,
                                             const DisplacementLimits& limits = {}) {
    storage::SqliteStore* st = store ? store->store.get() : store_->store.get();
    merge::MergeOptions options;
    options.displacement = limits;
    options.workers = 2;
    options.features.workers = 2;
    options.active_sessions = active;
    MapLayerOptions layers;
    layers.active_sessions = active;
    layers.settled_in_memory = settled_in_memory;
    auto pipeline = MergePipeline::Create(st, st, options, layers);
    EXPECT_TRUE(pipeline.ok()) << pipeline.status().ToString();
    return pipeline.ok() ? std::move(pipeline).value() : nullptr;
  }

  // A second copy of the template store, for a pipeline to compare with.
  std::unique_ptr<mt::TempStore> CopyOfTemplate(const std::string& suffix) {
    auto copy = std::make_unique<mt::TempStore>();
    copy->path = template_->path.string() + suffix;
    std::filesystem::copy_file(template_->path, copy->path,
                               std::filesystem::copy_options::overwrite_existing);
    auto opened = storage::SqliteStore::Open(copy->path);
    EXPECT_TRUE(opened.ok()) << opened.status().ToString();
    if (opened.ok()) copy->store = std::move(opened).value();
    return copy;
  }

  // Merges, commits as the daemon does and accepts; the outcome's session state.
  SessionState MergeAndCommit(MergePipeline& pipeline, const std::string& id,
                              mt::TempStore* store = nullptr) {
    MapStore* maps = store ? store->store.get() : this->maps();
    std::optional<MergeOutcome> outcome = pipeline.Merge(id, nullptr, not_cancelled_);
    EXPECT_TRUE(outcome.has_value());
    if (!outcome) return SessionState::kRejected;
    EXPECT_FALSE(outcome->rejected) << *outcome->rejected;
    if (outcome->rejected) return SessionState::kRejected;
    const merge::MergeResult& r = outcome->result;
    EXPECT_TRUE(maps->CommitVersion(r.state, id, r.session_state, r.session_reason,
                                    LayerBlobs(outcome->layers))
                    .ok());
    const SessionState state = r.session_state;
    EXPECT_TRUE(pipeline.Accept(std::move(*outcome)).ok());
    return state;
  }

  static mt::TempStore* template_;
  static std::string* first_;
  static std::string* second_;
  static std::string* third_;
  std::unique_ptr<mt::TempStore> store_;
  const std::atomic<bool> not_cancelled_{false};
};

mt::TempStore* MergePipelineTest::template_ = nullptr;
std::string* MergePipelineTest::first_ = nullptr;
std::string* MergePipelineTest::second_ = nullptr;
std::string* MergePipelineTest::third_ = nullptr;

TEST_F(MergePipelineTest, FirstWalkTrainsTheVocabularyAndBecomesVersionOneOnceAccepted) {
  std::unique_ptr<MergePipeline> pipeline = NewPipeline();
  ASSERT_NE(pipeline, nullptr);
  EXPECT_EQ(pipeline->LocalizationIndexOfHead(), nullptr);  // nothing to localize against yet
  std::optional<MergeOutcome> outcome = pipeline->Merge(*first_, nullptr, not_cancelled_);
  ASSERT_TRUE(outcome.has_value());
  ASSERT_FALSE(outcome->rejected) << *outcome->rejected;
  EXPECT_EQ(outcome->result.state.version, 1);
  EXPECT_EQ(outcome->result.session_state, SessionState::kMerged);
  ASSERT_NE(outcome->layers.lifelong, nullptr);
  EXPECT_GT(outcome->layers.lifelong->size(), 0u);
  EXPECT_TRUE(maps()->GetMapBlob(kVocabularyBlob).ok()) << "the first walk trains and stores it";
  EXPECT_TRUE(pipeline->head().sessions.empty()) << "the head moves only on Accept";

  ASSERT_TRUE(pipeline->Accept(std::move(*outcome)).ok());
  EXPECT_EQ(pipeline->head().sessions, std::vector<std::string>{*first_});
  EXPECT_NE(pipeline->head_layers().lifelong, nullptr);
  auto index = pipeline->LocalizationIndexOfHead();
  ASSERT_NE(index, nullptr);
  EXPECT_EQ(index->sessions, std::vector<std::string>{*first_});
}

TEST_F(MergePipelineTest, SecondWalkLinksToTheFirst) {
  std::unique_ptr<MergePipeline> pipeline = NewPipeline();
  ASSERT_NE(pipeline, nullptr);
  ASSERT_EQ(MergeAndCommit(*pipeline, *first_), SessionState::kMerged);
  std::optional<MergeOutcome> outcome = pipeline->Merge(*second_, nullptr, not_cancelled_);
  ASSERT_TRUE(outcome.has_value());
  ASSERT_FALSE(outcome->rejected) << *outcome->rejected;
  EXPECT_EQ(outcome->result.session_state, SessionState::kMerged) << outcome->result.session_reason;
  EXPECT_GT(outcome->result.diagnostics.edges_added, 0);
  EXPECT_EQ(outcome->result.state.version, 2);
  EXPECT_EQ(outcome->layers.version, 2);
}

TEST_F(MergePipelineTest, AFailingStageRejectsWithTheReasonAndLeavesTheHead) {
  std::unique_ptr<MergePipeline> pipeline = NewPipeline();
  ASSERT_NE(pipeline, nullptr);
  ASSERT_EQ(MergeAndCommit(*pipeline, *first_), SessionState::kMerged);
  const MapState before = pipeline->head();

  std::optional<MergeOutcome> unknown =
      pipeline->Merge("00000000-0000-4000-8000-000000000000", nullptr, not_cancelled_);
  ASSERT_TRUE(unknown.has_value());
  ASSERT_TRUE(unknown->rejected);
  EXPECT_NE(unknown->rejected->find("00000000-0000-4000-8000-000000000000"), std::string::npos)
      << *unknown->rejected;

  // A keyframe whose colour image does not decode: the feature stage fails, naming it.
  ASSERT_TRUE(sessions()->PutBlob(*second_, 0, BlobKind::kColor, "not a png").ok());
  std::optional<MergeOutcome> broken = pipeline->Merge(*second_, nullptr, not_cancelled_);
  ASSERT_TRUE(broken.has_value());
  ASSERT_TRUE(broken->rejected);
  EXPECT_NE(broken->rejected->find("vertex 0"), std::string::npos) << *broken->rejected;
  EXPECT_FALSE(broken->retry_may_help) << "a broken upload is not retried by itself";

  EXPECT_EQ(pipeline->head().version, before.version);
  EXPECT_EQ(pipeline->head().sessions, before.sessions);
}

// The third walk's edges move the earlier walks; with limits that allow no move at all the
// merge's own check refuses it. That is a refusal a later walk of the same places may undo,
// so the walk is picked for a retry once another walk of the lab merges, and once retried
// (here with the default limits, as after a change of config) it merges.
TEST_F(MergePipelineTest, AWalkRefusedByTheMergesChecksIsRetriedAfterAWalkOfTheSamePlaces) {
  DisplacementLimits none;
  none.max_translation = 1e-6;
  none.max_rotation = 1e-6;
  none.translation_per_metre = 0;
  none.rotation_per_metre = 0;
  {
    std::unique_ptr<MergePipeline> usual = NewPipeline();
    ASSERT_NE(usual, nullptr);
    ASSERT_EQ(MergeAndCommit(*usual, *first_), SessionState::kMerged);
    ASSERT_EQ(MergeAndCommit(*usual, *second_), SessionState::kMerged);
  }
  std::unique_ptr<MergePipeline> strict = NewPipeline(nullptr, 0, false, none);  // reloads
  ASSERT_NE(strict, nullptr);
  std::optional<MergeOutcome> refused = strict->Merge(*third_, nullptr, not_cancelled_);
  ASSERT_TRUE(refused.has_value());
  ASSERT_TRUE(refused->rejected) << "the third walk should move the earlier ones";
  EXPECT_NE(refused->rejected->find("implausibl"), std::string::npos) << *refused->rejected;
  EXPECT_TRUE(refused->retry_may_help);
  ASSERT_TRUE(sessions()->RecordRejection(*third_, *refused->rejected, true).ok());

  StatusOr<SessionSummary> waiting = sessions()->GetSessionSummary(*third_);
  ASSERT_TRUE(waiting.ok());
  EXPECT_EQ(waiting->state, SessionState::kRejected);
  EXPECT_TRUE(waiting->retry_may_help);
  StatusOr<std::vector<SessionSummary>> listed = sessions()->ListSessionsToRetry(3);
  ASSERT_TRUE(listed.ok());
  ASSERT_EQ(listed->size(), 1u);
  EXPECT_EQ(listed->front().id, *third_);

  const RetryOptions retries;
  std::vector<RetryDecision> picked = strict->SessionsToRetry(*listed, *second_, retries);
  ASSERT_EQ(picked.size(), 1u) << "the third walk walks the second one's lab";
  EXPECT_EQ(picked[0].session_id, *third_);
  EXPECT_GE(picked[0].shared_keyframes, retries.min_shared_keyframes);
  EXPECT_TRUE(strict->SessionsToRetry(*listed, "a session not in the map", retries).empty());
  SessionSummary spent = listed->front();
  spent.automatic_retries = retries.max_automatic_retries;
  EXPECT_TRUE(strict->SessionsToRetry({spent}, *second_, retries).empty()) << "budget spent";

  ASSERT_TRUE(sessions()->StartAutomaticRetry(*third_, "retry 1").ok());
  EXPECT_EQ(sessions()->StartAutomaticRetry(*third_, "retry 2").code(),
            StatusCode::kFailedPrecondition)
      << "a session already put back to received is not retried twice";
  StatusOr<SessionSummary> retried = sessions()->GetSessionSummary(*third_);
  ASSERT_TRUE(retried.ok());
  EXPECT_EQ(retried->state, SessionState::kReceived);
  EXPECT_EQ(retried->automatic_retries, 1);
  EXPECT_FALSE(retried->retry_may_help);
  StatusOr<std::vector<SessionSummary>> none_left = sessions()->ListSessionsToRetry(3);
  ASSERT_TRUE(none_left.ok());
  EXPECT_TRUE(none_left->empty());

  std::unique_ptr<MergePipeline> relaxed = NewPipeline();  // reloads the head from the store
  ASSERT_NE(relaxed, nullptr);
  EXPECT_EQ(MergeAndCommit(*relaxed, *third_), SessionState::kMerged);
}

TEST_F(MergePipelineTest, ACancelledMergeReturnsNothingAndChangesNothing) {
  std::unique_ptr<MergePipeline> pipeline = NewPipeline();
  ASSERT_NE(pipeline, nullptr);
  const std::atomic<bool> cancelled{true};
  EXPECT_FALSE(pipeline->Merge(*first_, nullptr, cancelled).has_value());
  EXPECT_TRUE(pipeline->head().sessions.empty());
  auto next = maps()->NextVersionNumber();
  ASSERT_TRUE(next.ok());
  EXPECT_EQ(*next, 1) << "no version was committed";
}

TEST_F(MergePipelineTest, APipelineReloadedFromTheStoreMergesAsOneThatNeverStopped) {
  std::unique_ptr<MergePipeline> running = NewPipeline();
  ASSERT_NE(running, nullptr);
  ASSERT_EQ(MergeAndCommit(*running, *first_), SessionState::kMerged);
  std::unique_ptr<MergePipeline> restarted = NewPipeline();  // reads what the commit stored
  ASSERT_NE(restarted, nullptr);
  EXPECT_EQ(restarted->head().sessions, running->head().sessions);

  std::optional<MergeOutcome> a = running->Merge(*second_, nullptr, not_cancelled_);
  std::optional<MergeOutcome> b = restarted->Merge(*second_, nullptr, not_cancelled_);
  ASSERT_TRUE(a && b);
  ASSERT_FALSE(a->rejected || b->rejected);
  EXPECT_EQ(a->result.session_state, b->result.session_state);
  EXPECT_EQ(a->result.diagnostics.edges_added, b->result.diagnostics.edges_added);
  EXPECT_TRUE(a->result.state == b->result.state) << "same poses, edges and sessions";
  EXPECT_EQ(a->layers.lifelong->size(), b->layers.lifelong->size());
}

}  // namespace
}  // namespace exomap::core::pipeline

namespace exomap::core::pipeline {
namespace {

// With one active session every merge settles the session before it, so the third merge
// folds into a settled layer the pipeline read back from the committed version instead of
// holding it: the map must be the one a pipeline that kept it in memory builds.
TEST_F(MergePipelineTest, ASettledLayerReadBackFromTheStoreGivesTheSameMap) {
  std::unique_ptr<mt::TempStore> other = CopyOfTemplate(".in-memory");
  std::unique_ptr<MergePipeline> dropping = NewPipeline(nullptr, /*active=*/1);
  std::unique_ptr<MergePipeline> keeping =
      NewPipeline(other.get(), /*active=*/1, /*settled_in_memory=*/true);
  ASSERT_TRUE(dropping && keeping);
  for (const std::string* id : {first_, second_, third_}) {
    ASSERT_EQ(MergeAndCommit(*dropping, *id), SessionState::kMerged);
    ASSERT_EQ(MergeAndCommit(*keeping, *id, other.get()), SessionState::kMerged);
    EXPECT_EQ(dropping->head_layers().settled, nullptr) << "not held between merges";
  }
  ASSERT_NE(keeping->head_layers().settled, nullptr);
  EXPECT_FALSE(keeping->head_layers().settled_sessions.ids.empty());
  EXPECT_EQ(dropping->head_layers().settled_sessions.ids,
            keeping->head_layers().settled_sessions.ids);
  EXPECT_TRUE(dropping->head() == keeping->head());
  EXPECT_EQ(change::SerializeOctree(*dropping->head_layers().lifelong),
            change::SerializeOctree(*keeping->head_layers().lifelong));
}

}  // namespace
}  // namespace exomap::core::pipeline
