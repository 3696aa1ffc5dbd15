#include "core/planning/footprint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/core/planning/planning_test_util.h"

namespace exomap::core::planning {
namespace {

using testing::MakeFloor;

// Brute force: every cell whose centre lies in the rotated footprint must be free; cells
// beyond the grid are not.
bool BruteForceValid(const NavigationGrid& nav, double x, double y, double yaw, double half) {
  for (int row = -20; row < nav.grid.height + 20; ++row) {
    for (int col = -20; col < nav.grid.width + 20; ++col) {
      const Eigen::Vector2d d = nav.grid.CenterOf(col, row) - Eigen::Vector2d(x, y);
      const double u = d.x() * std::cos(yaw) + d.y() * std::sin(yaw);
      const double v = -d.x() * std::sin(yaw) + d.y() * std::cos(yaw);
      if (std::abs(u) <= half && std::abs(v) <= half && !nav.IsFree(col, row)) return false;
    }
  }
  return true;
}

TEST(FootprintTest, PostNearTheBodyBlocksDependingOnYaw) {
  const NavigationGrid nav = MakeFloor(3, 3, [](double x, double y) {
    return !(std::abs(x - 1.5) < 0.03 && std::abs(y - 1.5) < 0.03);  // one blocked cell
  });
  const FootprintChecker checker(nav, PlannerOptions{});
  EXPECT_FALSE(checker.IsValid(1.3, 1.5, 0.0));       // 0.2 m: inside the half side
  EXPECT_TRUE(checker.IsValid(1.2, 1.5, 0.0));        // 0.3 m, facing it: clear
  EXPECT_FALSE(checker.IsValid(1.2, 1.5, M_PI / 4));  // 0.3 m, corner towards it
  EXPECT_TRUE(checker.IsValid(1.1, 1.5, M_PI / 4));   // 0.4 m: beyond the half diagonal
  EXPECT_TRUE(checker.IsValidAtSomeYaw(1.2, 1.5));
}

TEST(FootprintTest, AgreesWithBruteForceOnRandomPoses) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  const NavigationGrid nav = MakeFloor(3, 3, [&](double x, double y) { return unit(rng) > 0.01; });
  const FootprintChecker checker(nav, PlannerOptions{});
  int valid = 0;
  for (int i = 0; i < 300; ++i) {
    const double x = 3 * unit(rng), y = 3 * unit(rng), yaw = M_PI * (2 * unit(rng) - 1);
    const bool expected = BruteForceValid(nav, x, y, yaw, 0.25);
    EXPECT_EQ(checker.IsValid(x, y, yaw), expected) << x << " " << y << " " << yaw;
    valid += expected;
  }
  EXPECT_GT(valid, 5);  // both outcomes were exercised
  EXPECT_LT(valid, 295);
}

TEST(FootprintTest, MotionThroughANarrowGapNeedsTheHeadingAlongIt) {
  // A corridor 0.6 m wide along x: passable facing along it, not across or diagonally.
  const NavigationGrid nav = MakeFloor(4, 3, [](double x, double y) { return std::abs(y - 1.5) < 0.3; });
  const FootprintChecker checker(nav, PlannerOptions{});
  EXPECT_TRUE(checker.IsMotionValid({0.5, 1.5}, {3.5, 1.5}));
  EXPECT_FALSE(checker.IsMotionValid({1.0, 1.45}, {1.05, 1.55}));  // turns the corners outward
  EXPECT_FALSE(checker.IsMotionValid({0.5, 1.5}, {3.5, 1.7}));      // drifts into the wall
}

}  // namespace
}  // namespace exomap::core::planning
