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

}  // namespace
}  // namespace exomap::server
