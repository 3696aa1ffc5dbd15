// MergeJob's automatic retries, on a real SQLite store without gRPC, as exomapd's merge
// worker runs them. What a user would notice: a walk refused by the merge's own checks is
// recorded as one a retry may help, and once another walk of the same places merges it is
// put back to received, counted against its budget, handed to the merge queue and merged;
// a walk refused for what it holds is never retried by itself.

#include "server/merge_job.h"

#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <vector>

#include "tests/core/merge/merge_test_world.h"

namespace exomap::server {
namespace {

namespace mt = core::merge::testing;
using core::SessionState;

// Limits that allow no move of an earlier session at all: any walk whose edges move an
// earlier walk is refused.
core::DisplacementLimits NoMoveAllowed() {
  core::DisplacementLimits none;
  none.max_translation = 1e-6;
  none.max_rotation = 1e-6;
  none.translation_per_metre = 0;
  none.rotation_per_metre = 0;
  return none;
}

std::unique_ptr<MergeJob> NewJob(mt::TempStore& store, const core::DisplacementLimits& limits) {
  core::merge::MergeOptions options;
  options.workers = 2;
  options.features.workers = 2;
  options.displacement = limits;
  auto job = MergeJob::Create(store.store.get(), store.store.get(), options);
  EXPECT_TRUE(job.ok()) << job.status().ToString();
  return job.ok() ? std::move(job).value() : nullptr;
}

SessionState StateOf(mt::TempStore& store, const std::string& id) {
  auto summary = store.store->GetSessionSummary(id);
  EXPECT_TRUE(summary.ok()) << summary.status().ToString();
  return summary.ok() ? summary->state : SessionState::kReceived;
}

// Simulates lab walks 0..count-1 of the test world (seeds first_seed, first_seed + 1, ...)
// into the store; their ids in that order, fewer (with a gtest failure) on error.
std::vector<std::string> StoreLabWalks(mt::TempStore& store, int count, uint64_t first_seed) {
  const sim::World world = sim::testing::TestWorld();
  auto renderer = sim::Renderer::Create(world);
  EXPECT_TRUE(renderer.ok()) << renderer.status().ToString();
  std::vector<std::string> walks;
  for (int i = 0; renderer.ok() && i < count; ++i) {
    auto walk = mt::SimulateAndStore(world, **renderer, mt::LabWalk(i), first_seed + i,
                                     "walk " + std::to_string(i), store.store.get());
    EXPECT_TRUE(walk.ok()) << walk.status().ToString();
    if (!walk.ok()) break;
    walks.push_back(walk->session.header.id);
  }
  return walks;
}

TEST(MergeRetriesTest, ARefusedWalkIsMergedAfterALaterWalkOfTheSamePlaces) {
  auto store = mt::OpenTempStore("merge_retries");
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  mt::TempStore& st = **store;
  const std::vector<std::string> walks = StoreLabWalks(st, 4, 41);
  ASSERT_EQ(walks.size(), 4u);
  ProgressBoard board;
  const std::atomic<bool> not_cancelled{false};

  {
    std::unique_ptr<MergeJob> usual = NewJob(st, core::DisplacementLimits{});
    ASSERT_NE(usual, nullptr);
    for (int i = 0; i < 2; ++i) usual->Run(walks[i], board, not_cancelled);
  }
  ASSERT_EQ(StateOf(st, walks[0]), SessionState::kMerged);
  ASSERT_EQ(StateOf(st, walks[1]), SessionState::kMerged);
  std::unique_ptr<MergeJob> strict = NewJob(st, NoMoveAllowed());  // as if restarted with them
  ASSERT_NE(strict, nullptr);
  strict->Run(walks[2], board, not_cancelled);
  ASSERT_EQ(StateOf(st, walks[2]), SessionState::kRejected) << "walk 2 moves earlier walks";
  auto refused = st.store->GetSessionSummary(walks[2]);
  ASSERT_TRUE(refused.ok());
  EXPECT_TRUE(refused->retry_may_help) << refused->reason;
  EXPECT_EQ(refused->automatic_retries, 0);

  // The administrator relaxes the limits (the daemon restarts with them); the next walk of
  // the lab merges, and walk 2 is handed back to the queue by itself.
  std::unique_ptr<MergeJob> relaxed = NewJob(st, core::DisplacementLimits{});
  ASSERT_NE(relaxed, nullptr);
  std::vector<std::string> requeued;
  core::pipeline::RetryOptions retries;
  retries.max_automatic_retries = 2;
  relaxed->set_retries(retries, [&](const std::string& id) { requeued.push_back(id); });
  relaxed->Run(walks[3], board, not_cancelled);
  ASSERT_EQ(StateOf(st, walks[3]), SessionState::kMerged);
  ASSERT_EQ(requeued, std::vector<std::string>{walks[2]});
  auto retried = st.store->GetSessionSummary(walks[2]);
  ASSERT_TRUE(retried.ok());
  EXPECT_EQ(retried->state, SessionState::kReceived);
  EXPECT_EQ(retried->automatic_retries, 1);
  EXPECT_NE(retried->reason.find("automatic retry 1 of 2"), std::string::npos) << retried->reason;
  EXPECT_NE(retried->reason.find(walks[3]), std::string::npos) << "names the walk that merged";

  relaxed->Run(walks[2], board, not_cancelled);
  EXPECT_EQ(StateOf(st, walks[2]), SessionState::kMerged);
  EXPECT_EQ(relaxed->head().sessions.size(), 4u);
}

TEST(MergeRetriesTest, AWalkRefusedForWhatItHoldsIsNotRetriedByItself) {
  auto store = mt::OpenTempStore("merge_no_retries");
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  mt::TempStore& st = **store;
  const std::vector<std::string> walks = StoreLabWalks(st, 3, 51);
  ASSERT_EQ(walks.size(), 3u);
  ASSERT_TRUE(st.store->PutBlob(walks[1], 0, core::BlobKind::kColor, "not a png").ok());
  std::unique_ptr<MergeJob> job = NewJob(st, core::DisplacementLimits{});
  ASSERT_NE(job, nullptr);
  std::vector<std::string> requeued;
  job->set_retries({}, [&](const std::string& id) { requeued.push_back(id); });
  ProgressBoard board;
  const std::atomic<bool> not_cancelled{false};
  for (const std::string& id : walks) job->Run(id, board, not_cancelled);
  ASSERT_EQ(StateOf(st, walks[1]), SessionState::kRejected);
  auto broken = st.store->GetSessionSummary(walks[1]);
  ASSERT_TRUE(broken.ok());
  EXPECT_FALSE(broken->retry_may_help) << broken->reason;
  EXPECT_EQ(StateOf(st, walks[2]), SessionState::kMerged);
  EXPECT_TRUE(requeued.empty()) << "the broken walk was handed back: " << requeued.front();
}

// The real store, whose next `failures` commits fail with `code` before reaching it, as a
// store that is busy with another writer or a full disk would fail them.
class FailingCommits final : public core::MapStore {
 public:
  FailingCommits(core::MapStore* store, int failures, core::StatusCode code)
      : store_(store), failures_(failures), code_(code) {}
  int commits_tried = 0;

  core::Status CommitVersion(const core::MapState& state, const std::string& session,
                             SessionState session_state, const std::string& reason,
                             const std::map<std::string, std::string>& blobs) override {
    ++commits_tried;
    if (failures_-- > 0) return core::Status(code_, "database is locked (injected)");
    return store_->CommitVersion(state, session, session_state, reason, blobs);
  }
  core::StatusOr<core::MapState> LoadHead() override { return store_->LoadHead(); }
  core::StatusOr<core::MapState> LoadVersion(int64_t v) override { return store_->LoadVersion(v); }
  core::StatusOr<int64_t> NextVersionNumber() override { return store_->NextVersionNumber(); }
  core::StatusOr<std::string> GetVersionBlob(int64_t v, const std::string& name) override {
    return store_->GetVersionBlob(v, name);
  }
  core::StatusOr<core::RollbackResult> Rollback(int64_t v) override { return store_->Rollback(v); }
  core::StatusOr<std::vector<core::MapVersionInfo>> ListVersions() override {
    return store_->ListVersions();
  }
  core::Status ReplaceVocabulary(const std::string& name, const std::string& vocabulary,
                                 const std::vector<core::KeyframeBowBlob>& bows) override {
    return store_->ReplaceVocabulary(name, vocabulary, bows);
  }
  core::StatusOr<std::string> GetMapBlob(const std::string& name) override {
    return store_->GetMapBlob(name);
  }
  core::Status PutMapBlob(const std::string& name, const std::string& bytes) override {
    return store_->PutMapBlob(name, bytes);
  }

 private:
  core::MapStore* store_;
  int failures_;
  core::StatusCode code_;
};

std::unique_ptr<MergeJob> JobOn(mt::TempStore& st, core::MapStore* maps) {
  core::merge::MergeOptions options;
  options.workers = 2;
  options.features.workers = 2;
  auto job = MergeJob::Create(st.store.get(), maps, options);
  EXPECT_TRUE(job.ok()) << job.status().ToString();
  if (!job.ok()) return nullptr;
  (*job)->set_commit_retry({{0.0, 0.0}});
  return std::move(job).value();
}

TEST(MergeCommitTest, ACommitThatFailsForAPassingCauseIsTriedAgainAndMerges) {
  auto store = mt::OpenTempStore("merge_commit_busy");
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  mt::TempStore& st = **store;
  const std::vector<std::string> walks = StoreLabWalks(st, 1, 61);
  ASSERT_EQ(walks.size(), 1u);
  FailingCommits busy(st.store.get(), 2, core::StatusCode::kUnavailable);
  std::unique_ptr<MergeJob> job = JobOn(st, &busy);
  ASSERT_NE(job, nullptr);
  ProgressBoard board;
  const std::atomic<bool> not_cancelled{false};
  job->Run(walks[0], board, not_cancelled);
  EXPECT_EQ(busy.commits_tried, 3);
  EXPECT_EQ(StateOf(st, walks[0]), SessionState::kMerged);
  auto head = st.store->LoadHead();
  ASSERT_TRUE(head.ok());
  EXPECT_EQ(head->version, 1);
}

TEST(MergeCommitTest, ACommitThatKeepsFailingForAPassingCauseLeavesTheSessionRetriable) {
  auto store = mt::OpenTempStore("merge_commit_full");
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  mt::TempStore& st = **store;
  const std::vector<std::string> walks = StoreLabWalks(st, 1, 62);
  ASSERT_EQ(walks.size(), 1u);
  FailingCommits full(st.store.get(), 100, core::StatusCode::kResourceExhausted);
  std::unique_ptr<MergeJob> job = JobOn(st, &full);
  ASSERT_NE(job, nullptr);
  ProgressBoard board;
  const std::atomic<bool> not_cancelled{false};
  job->Run(walks[0], board, not_cancelled);
  EXPECT_EQ(full.commits_tried, 3) << "the first attempt and one after each of two waits";
  auto rejected = st.store->GetSessionSummary(walks[0]);
  ASSERT_TRUE(rejected.ok());
  EXPECT_EQ(rejected->state, SessionState::kRejected);
  EXPECT_TRUE(rejected->retry_may_help) << "a full disk is no fault of the walk";
  EXPECT_NE(rejected->reason.find("after 3 attempts"), std::string::npos) << rejected->reason;
  auto head = st.store->LoadHead();
  ASSERT_TRUE(head.ok());
  EXPECT_EQ(head->version, 0) << "nothing committed";

  // A cause that will not pass (a constraint, a broken file) is not tried again.
  auto other = mt::OpenTempStore("merge_commit_broken");
  ASSERT_TRUE(other.ok());
  const std::vector<std::string> more = StoreLabWalks(**other, 1, 63);
  ASSERT_EQ(more.size(), 1u);
  FailingCommits broken((*other)->store.get(), 100, core::StatusCode::kDataLoss);
  std::unique_ptr<MergeJob> second = JobOn(**other, &broken);
  ASSERT_NE(second, nullptr);
  second->Run(more[0], board, not_cancelled);
  EXPECT_EQ(broken.commits_tried, 1);
  auto refused = (*other)->store->GetSessionSummary(more[0]);
  ASSERT_TRUE(refused.ok());
  EXPECT_FALSE(refused->retry_may_help) << refused->reason;
}

}  // namespace
}  // namespace exomap::server
