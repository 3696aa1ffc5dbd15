#include "core/common/union_find.h"

#include <gtest/gtest.h>

namespace exomap::core {
namespace {

TEST(UnionFind, StartsAsSingletons) {
  UnionFind sets(4);
  EXPECT_EQ(sets.Size(), 4u);
  EXPECT_EQ(sets.SetCount(), 4);
  for (int32_t i = 0; i < 4; ++i) EXPECT_EQ(sets.Find(i), i);
  EXPECT_FALSE(sets.Connected(0, 1));
}

TEST(UnionFind, UniteSaysWhetherItJoinedTwoSets) {
  UnionFind sets(3);
  EXPECT_TRUE(sets.Unite(0, 1));
  EXPECT_FALSE(sets.Unite(1, 0));
  EXPECT_TRUE(sets.Unite(2, 1));
  EXPECT_FALSE(sets.Unite(0, 2));
  EXPECT_EQ(sets.SetCount(), 1);
  EXPECT_TRUE(sets.Connected(0, 2));
}

TEST(UnionFind, SetIsNamedBySmallestElementWhateverTheUnionOrder) {
  UnionFind forward(6), backward(6);
  for (int32_t i = 5; i > 2; --i) forward.Unite(i, i - 1);  // {2,3,4,5}
  for (int32_t i = 2; i < 5; ++i) backward.Unite(i, i + 1);
  for (int32_t i = 2; i < 6; ++i) {
    EXPECT_EQ(forward.Find(i), 2);
    EXPECT_EQ(backward.Find(i), 2);
  }
  EXPECT_EQ(forward.Find(1), 1);
}

TEST(UnionFind, SetIdsAreDenseInOrderOfFirstElement) {
  UnionFind sets(6);
  sets.Unite(4, 1);
  sets.Unite(5, 3);
  sets.Unite(3, 0);
  // Sets: {0,3,5} {1,4} {2}
  EXPECT_EQ(sets.SetIds(), (std::vector<int32_t>{0, 1, 2, 0, 1, 0}));
  EXPECT_EQ(sets.SetCount(), 3);
}

TEST(UnionFind, AddedElementsJoinLikeTheOthers) {
  UnionFind sets(2);
  EXPECT_EQ(sets.Add(), 2);
  EXPECT_EQ(sets.Size(), 3u);
  EXPECT_EQ(sets.SetCount(), 3);
  EXPECT_TRUE(sets.Unite(2, 1));
  EXPECT_EQ(sets.Find(2), 1);
  EXPECT_FALSE(sets.Connected(0, 2));
}

TEST(UnionFind, LongChainStaysCorrect) {
  constexpr int32_t kCount = 100000;
  UnionFind sets(kCount);
  for (int32_t i = kCount - 1; i > 0; --i) sets.Unite(i, i - 1);
  EXPECT_EQ(sets.SetCount(), 1);
  EXPECT_EQ(sets.Find(kCount - 1), 0);
}

}  // namespace
}  // namespace exomap::core
