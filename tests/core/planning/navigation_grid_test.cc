#include "core/planning/navigation_grid.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>

namespace exomap::core::planning {
namespace {

// A flat 4 x 4 m floor at z = 0, fully traversable.
terrain::ElevationMap FlatFloor() {
  terrain::ElevationMap map;
  map.grid.resolution = 0.05;
  map.grid.width = map.grid.height = 80;
  map.elevation.assign(map.grid.cell_count(), 0.0f);
  map.traversability.assign(map.grid.cell_count(), 1.0f);
  return map;
}

// Marks a horizontal plate of occupied voxels over [x0, x1] x [y0, y1] at height z.
void AddPlate(octomap::OcTree& tree, double x0, double x1, double y0, double y1, double z) {
  for (double x = x0; x <= x1; x += 0.05) {
    for (double y = y0; y <= y1; y += 0.05) tree.updateNode(octomap::point3d(x, y, z), true);
  }
}

bool FreeAt(const NavigationGrid& nav, double x, double y) {
  const Eigen::Vector2i c = nav.grid.CellOf(x, y);
  return nav.IsFree(c.x(), c.y());
}

TEST(NavigationGridTest, TableAtChestHeightBlocksAndBeamAboveHeadDoesNot) {
  octomap::OcTree tree(0.05);
  AddPlate(tree, 0.52, 1.48, 0.52, 1.48, 1.2);  // table top, 1.2 m
  AddPlate(tree, 2.52, 3.48, 0.52, 3.48, 2.2);  // beam, 2.2 m
  AddPlate(tree, 0.02, 3.98, 2.02, 2.48, 0.02); // floor voxels: ground, not an obstacle
  const NavigationGrid nav = BuildNavigationGrid(FlatFloor(), &tree, PlannerOptions{});
  EXPECT_FALSE(FreeAt(nav, 1.0, 1.0));
  EXPECT_FALSE(FreeAt(nav, 0.55, 1.45));
  EXPECT_TRUE(FreeAt(nav, 0.4, 1.0));
  EXPECT_TRUE(FreeAt(nav, 3.0, 1.0));  // under the beam
  EXPECT_TRUE(FreeAt(nav, 1.0, 2.2));  // on floor voxels
  const NavigationGrid no_octree = BuildNavigationGrid(FlatFloor(), nullptr, PlannerOptions{});
  EXPECT_TRUE(FreeAt(no_octree, 1.0, 1.0));
}

TEST(NavigationGridTest, OverhangIsJudgedAgainstTheLocalGround) {
  terrain::ElevationMap map = FlatFloor();
  for (int64_t i = 0; i < map.grid.cell_count(); ++i) {
    if (i % map.grid.width >= 40) map.elevation[i] = 1.0f;  // a raised half (x >= 2 m)
  }
  octomap::OcTree tree(0.05);
  AddPlate(tree, 0.52, 3.48, 0.52, 1.48, 2.5);  // 2.5 m: above head at z = 0, not at z = 1
  const NavigationGrid nav = BuildNavigationGrid(map, &tree, PlannerOptions{});
  EXPECT_TRUE(FreeAt(nav, 1.0, 1.0));
  EXPECT_FALSE(FreeAt(nav, 3.0, 1.0));
}

TEST(NavigationGridTest, UnknownAndUntraversableCellsAreNotFree) {
  terrain::ElevationMap map = FlatFloor();
  // A 4 x 4 cell unobserved patch: too wide for the small-hole filling to close.
  for (int row = 10; row < 14; ++row) {
    for (int col = 10; col < 14; ++col) {
      map.elevation[map.grid.Index(col, row)] = terrain::kUnknown;
      map.traversability[map.grid.Index(col, row)] = terrain::kUnknown;
    }
  }
  const int64_t unknown = map.grid.Index(11, 11), steep = map.grid.Index(20, 20);
  map.traversability[steep] = 0.0f;  // a step reaching h*
  const NavigationGrid nav = BuildNavigationGrid(map, nullptr, PlannerOptions{});
  EXPECT_FALSE(nav.free[unknown]);
  EXPECT_FALSE(nav.free[steep]);
  EXPECT_TRUE(nav.free[map.grid.Index(30, 30)]);
  EXPECT_FLOAT_EQ(nav.clearance[map.grid.Index(11, 14)], 0.05f);
  EXPECT_FLOAT_EQ(nav.clearance[map.grid.Index(0, 40)], 0.05f);  // the grid's edge counts
}

TEST(NavigationGridTest, UpdateRecomputesOnlyTheRegions) {
  terrain::ElevationMap map = FlatFloor();
  NavigationGrid nav = BuildNavigationGrid(map, nullptr, PlannerOptions{});
  octomap::OcTree tree(0.05);
  AddPlate(tree, 0.52, 3.48, 0.52, 0.98, 1.0);  // a long shelf
  UpdateNavigationGrid(nav, map, &tree, {{{0.5, 0.5}, {2.0, 1.0}}}, PlannerOptions{});
  EXPECT_FALSE(FreeAt(nav, 1.0, 0.75));
  EXPECT_TRUE(FreeAt(nav, 3.0, 0.75));  // outside the region: left as it was
  const NavigationGrid full = BuildNavigationGrid(map, &tree, PlannerOptions{});
  EXPECT_FALSE(FreeAt(full, 3.0, 0.75));
  EXPECT_FLOAT_EQ(nav.ClearanceAt(1.0, 0.4), 0.1f);  // clearance follows the update
}

}  // namespace
}  // namespace exomap::core::planning
