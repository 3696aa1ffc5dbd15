// The roadmap on maps built from terrain and octree, and on floors sampling alone serves badly.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <chrono>

#include "core/planning/grid_astar.h"
#include "core/planning/roadmap.h"
#include "tests/core/planning/planning_test_util.h"

namespace exomap::core::planning {
namespace {

using Clock = std::chrono::steady_clock;

// A flat 6 x 3 m floor at z = 0.3 m with an occupied plate across it (x in [2.5, 3.5]) at
// plate_height above the ground.
struct FloorWithPlate {
  terrain::ElevationMap elevation;
  octomap::OcTree tree{0.05};

  explicit FloorWithPlate(double plate_height) {
    elevation.grid.resolution = 0.05;
    elevation.grid.width = 120;
    elevation.grid.height = 60;
    elevation.elevation.assign(elevation.grid.cell_count(), 0.3f);
    elevation.traversability.assign(elevation.grid.cell_count(), 1.0f);
    for (double x = 2.52; x < 3.5; x += 0.05) {
      for (double y = 0.02; y < 3.0; y += 0.05) {
        tree.updateNode(octomap::point3d(x, y, 0.3 + plate_height), true);
      }
    }
  }
};

// The milestone count ends the build, never the clock, so a loaded machine builds the same
// roadmap as a quiet one.
PlannerOptions SmallOptions() {
  PlannerOptions options;
  options.max_milestones = 800;
  options.roadmap_seconds = 600;
  return options;
}

// A deadline no query here comes near (a passed one would cut the search and skip the
// shortcut on a starved machine); how fast queries are is planning_bench's to measure.
Clock::time_point FarDeadline() { return Clock::now() + std::chrono::minutes(10); }

TEST(RoadmapMapTest, TableBlocksTheBodyAndBeamAboveTheHeadDoesNot) {
  const Eigen::Vector2d start(1.0, 1.5), goal(5.0, 1.5);
  FloorWithPlate table(1.2), beam(2.2);
  auto under_table = Roadmap::Build(BuildNavigationGrid(table.elevation, &table.tree, SmallOptions()),
                                    &table.elevation, SmallOptions());
  auto under_beam = Roadmap::Build(BuildNavigationGrid(beam.elevation, &beam.tree, SmallOptions()),
                                   &beam.elevation, SmallOptions());
  ASSERT_TRUE(under_table.ok() && under_beam.ok());
  EXPECT_EQ((*under_table)->Plan(start, goal, FarDeadline()).status,
            PlanStatus::kDisconnected);
  const PlannedPath path = (*under_beam)->Plan(start, goal, FarDeadline());
  ASSERT_EQ(path.status, PlanStatus::kOk);
  EXPECT_NEAR(path.length, 4.0, 0.01);  // straight under the beam
  EXPECT_NEAR(path.waypoints.front().z, 0.3, 1e-6);  // z from the elevation map
}

TEST(RoadmapMapTest, WaypointsOnUnobservedWalkedFloorTakeTheGroundAround) {
  FloorWithPlate floor(2.2);
  // A 30 cm unobserved patch around the start, walkable because it was walked on.
  std::vector<Eigen::Vector2d> walked = {{1.0, 1.5}, {1.01, 1.5}};
  for (int row = 27; row < 33; ++row)
    for (int col = 17; col < 23; ++col) {
      floor.elevation.elevation[floor.elevation.grid.Index(col, row)] = terrain::kUnknown;
      floor.elevation.traversability[floor.elevation.grid.Index(col, row)] = terrain::kUnknown;
    }
  NavigationGrid nav = BuildNavigationGrid(floor.elevation, &floor.tree, SmallOptions());
  MarkWalkedCells(nav, floor.elevation, {walked}, 0.4);
  auto roadmap = Roadmap::Build(std::move(nav), &floor.elevation, SmallOptions());
  ASSERT_TRUE(roadmap.ok());
  const PlannedPath path =
      (*roadmap)->Plan({1.0, 1.5}, {5.0, 1.5}, FarDeadline());
  ASSERT_EQ(path.status, PlanStatus::kOk) << path.message;
  EXPECT_NEAR(path.waypoints.front().z, 0.3, 1e-6) << "not 0: the floor around is at 0.3 m";
}

TEST(RoadmapMapTest, NarrowDoorIsFoundEvenWithFewSamples) {
  // A door 0.6 m wide: the 0.5 m body passes facing through it, within 5 cm of its middle.
  const NavigationGrid room = testing::MakeWalledRoom({{3.0, 0.6}});
  PlannerOptions options;
  options.max_milestones = 200;
  options.roadmap_seconds = 600;  // the count ends the build, never the clock
  auto roadmap = Roadmap::Build(room, nullptr, options);
  ASSERT_TRUE(roadmap.ok());
  const Eigen::Vector2d start(2.0, 1.0), goal(8.0, 5.0);
  const GridAStarResult optimum = GridAStar(room, options).Plan(start, goal);
  ASSERT_TRUE(optimum.found);
  const PlannedPath path = (*roadmap)->Plan(start, goal, FarDeadline());
  ASSERT_EQ(path.status, PlanStatus::kOk) << path.message;
  EXPECT_LT(path.length, 1.05 * optimum.length);
  EXPECT_EQ((*roadmap)->stats().components, 1);
}

}  // namespace
}  // namespace exomap::core::planning
