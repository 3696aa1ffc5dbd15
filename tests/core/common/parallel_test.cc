// ParallelFor must visit every item once and report errors as a sequential loop would.

#include "core/common/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <vector>

namespace exomap::core {
namespace {

TEST(ParallelForTest, RunsEveryItemOnce) {
  for (int workers : {1, 2, 7}) {
    std::vector<std::atomic<int>> visits(1000);
    ASSERT_TRUE(ParallelFor(visits.size(), workers, [&](size_t i) {
                  ++visits[i];
                  return Status::Ok();
                }).ok());
    for (const auto& v : visits) ASSERT_EQ(v.load(), 1) << workers << " workers";
  }
}

TEST(ParallelForTest, ReturnsTheLowestFailingItemsError) {
  for (int workers : {1, 3}) {
    Status s = ParallelFor(500, workers, [](size_t i) {
      return i % 97 == 42 ? InvalidArgument("item " + std::to_string(i)) : Status::Ok();
    });
    EXPECT_EQ(s.message(), "item 42") << workers << " workers";
  }
}

TEST(ParallelForTest, NothingToDoIsOk) {
  EXPECT_TRUE(ParallelFor(0, 4, [](size_t) { return InvalidArgument("never called"); }).ok());
}

TEST(ParallelForTest, ZeroWorkersMeansEveryCore) {
  EXPECT_GE(WorkerCount(0), 1);
  EXPECT_EQ(WorkerCount(3), 3);
}

}  // namespace
}  // namespace exomap::core
