// MergeQueue::RunExclusive: administrative tasks (rollback, remerge, retraining) run on the
// worker between merges, never during one, before merges still queued, and a stopped queue
// refuses them instead of hanging the caller.

#include "server/merge_queue.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <thread>
#include <vector>

namespace exomap::server {
namespace {

using namespace std::chrono_literals;

TEST(MergeQueueTest, ExclusiveTaskWaitsForTheRunningMergeAndGoesBeforeQueuedOnes) {
  std::atomic<bool> merging{false};
  std::atomic<bool> overlap{false};
  std::mutex order_mutex;
  std::vector<std::string> order;
  std::promise<void> first_started;
  MergeQueue queue([&](const std::string& id, ProgressBoard&, const std::atomic<bool>&) {
    merging = true;
    if (id == "a") first_started.set_value();
    std::this_thread::sleep_for(100ms);
    {
      std::lock_guard<std::mutex> lock(order_mutex);
      order.push_back(id);
    }
    merging = false;
  });
  queue.Enqueue("a");
  queue.Enqueue("b");
  first_started.get_future().wait();
  core::Status status = queue.RunExclusive([&] {
    if (merging) overlap = true;
    std::lock_guard<std::mutex> lock(order_mutex);
    order.push_back("task");
    return core::NotFound("the task's own status");
  });
  EXPECT_EQ(status.code(), core::StatusCode::kNotFound) << "the task's status is returned";
  EXPECT_FALSE(overlap);
  while (queue.pending() > 0) std::this_thread::sleep_for(5ms);
  std::this_thread::sleep_for(150ms);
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
  for (int i = 0; i < 200 && merged == 0; ++i) std::this_thread::sleep_for(5ms);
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

}  // namespace
}  // namespace exomap::server
