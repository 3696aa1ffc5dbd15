// MergeQueue::RunExclusive: administrative tasks (rollback, remerge, retraining) run on the
// worker between merges, never during one, before merges still queued, and a stopped queue
// refuses them instead of hanging the caller.

#include "server/merge_queue.h"

#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace exomap::server {
namespace {

TEST(MergeQueueTest, ExclusiveTaskWaitsForTheRunningMergeAndGoesBeforeQueuedOnes) {
  // Merge "a" is held running until the task is queued behind it, so the order cannot
  // depend on how fast either thread happens to be.
  std::promise<void> a_started;
  std::promise<void> release_a;
  std::shared_future<void> a_released = release_a.get_future().share();
  std::atomic<bool> merging{false};
  std::atomic<bool> overlap{false};
  std::mutex order_mutex;
  std::vector<std::string> order;
  MergeQueue queue([&](const std::string& id, ProgressBoard&, const std::atomic<bool>&) {
    merging = true;
    if (id == "a") {
      a_started.set_value();
      a_released.wait();
    }
    {
      std::lock_guard<std::mutex> lock(order_mutex);
      order.push_back(id);
    }
    merging = false;
  });
  queue.Enqueue("a");
  queue.Enqueue("b");
  a_started.get_future().wait();
  std::future<core::Status> task = std::async(std::launch::async, [&] {
    return queue.RunExclusive([&] {
      if (merging) overlap = true;
      std::lock_guard<std::mutex> lock(order_mutex);
      order.push_back("task");
      return core::NotFound("the task's own status");
    });
  });
  queue.WaitUntilTasksQueued(1);  // while "a" still runs and "b" waits
  release_a.set_value();
  const core::Status status = task.get();
  EXPECT_EQ(status.code(), core::StatusCode::kNotFound) << "the task's status is returned";
  EXPECT_FALSE(overlap);
  queue.WaitUntilIdle();
  std::lock_guard<std::mutex> lock(order_mutex);
  EXPECT_EQ(order, (std::vector<std::string>{"a", "task", "b"}));
}

TEST(MergeQueueTest, ThrowingTaskIsInternalAndTheWorkerKeepsGoing) {
  std::atomic<int> merged{0};
  MergeQueue queue([&](const std::string&, ProgressBoard&, const std::atomic<bool>&) { ++merged; });
  core::Status thrown = queue.RunExclusive([]() -> core::Status { throw std::runtime_error("bug"); });
  EXPECT_EQ(thrown.code(), core::StatusCode::kInternal);
  EXPECT_NE(thrown.message().find("bug"), std::string::npos);
  queue.Enqueue("x");
  queue.WaitUntilIdle();
  EXPECT_EQ(merged, 1);
}

TEST(MergeQueueTest, StoppedQueueRefusesTasks) {
  MergeQueue queue([](const std::string&, ProgressBoard&, const std::atomic<bool>&) {});
  queue.Stop();
  bool ran = false;
  core::Status status = queue.RunExclusive([&] {
    ran = true;
    return core::Status::Ok();
  });
  EXPECT_EQ(status.code(), core::StatusCode::kUnavailable);
  EXPECT_FALSE(ran);
}

TEST(MergeQueueTest, WaitingForIdleEndsWhenTheWorkerHasStopped) {
  MergeQueue queue([](const std::string&, ProgressBoard&, const std::atomic<bool>&) {});
  queue.Stop();
  queue.Enqueue("never-merged");  // stays in the store for the next start
  queue.WaitUntilIdle();
  queue.WaitUntilTasksQueued(1);
  EXPECT_EQ(queue.pending(), 1u);
}

}  // namespace
}  // namespace exomap::server
