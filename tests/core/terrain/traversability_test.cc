// Elevation and traversability on known geometry (paper Sec. III-C): steps within and
// beyond h*, unknown cells, and the stride window at the grid's edges.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/terrain/elevation_builder.h"
#include "core/terrain/overhang_filter.h"
#include "tests/core/terrain/scene.h"

namespace exomap::core::terrain {
namespace {

using testing::AddBlock;
using testing::AddFloor;
using testing::AddPlate;

// Floor for x < 2, a platform of `height` (riser and top) for x >= 2, over y in [0, 4).
ElevationMap StepMap(double height) {
  std::vector<Eigen::Vector3f> cloud;
  AddFloor(cloud, 0, 2, 0, 4);
  AddBlock(cloud, 2, 2.05, 0, 4, 0.05, height);
  AddPlate(cloud, 2, 4, 0, 4, height);
  TerrainOptions options;
  ElevationMap map = BuildElevationMap(
      FilterOverhangs(cloud, options),
      AlignedGridCovering(Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(3.99, 3.99)), 0.05));
  ComputeTraversability(map, options);
  return map;
}

float TraversabilityAt(const ElevationMap& map, double x, double y) {
  const Eigen::Vector2i c = map.grid.CellOf(x, y);
  return map.traversability[map.grid.Index(c.x(), c.y())];
}

TEST(TraversabilityTest, TenCentimetreStepIsTraversable) {
  const ElevationMap map = StepMap(0.10);
  float lowest = 1;
  for (float t : map.traversability) lowest = std::min(lowest, t);
  EXPECT_GT(lowest, 0.0f) << "a 10 cm step is below h* = 15 cm";
  EXPECT_LT(TraversabilityAt(map, 1.99, 2.0), 1.0f) << "the step edge must cost something";
  EXPECT_FLOAT_EQ(TraversabilityAt(map, 1.0, 2.0), 1.0f);
}

TEST(TraversabilityTest, ThirtyCentimetreStepIsNotTraversable) {
  const ElevationMap map = StepMap(0.30);
  // The riser and the platform's rim are obstacles: no footprint may cover them...
  EXPECT_FLOAT_EQ(TraversabilityAt(map, 2.02, 2.0), 0.0f);
  EXPECT_FLOAT_EQ(TraversabilityAt(map, 2.1, 2.0), 0.0f);
  EXPECT_FLOAT_EQ(TraversabilityAt(map, 2.35, 2.0), 0.0f);
  // ...while the floor up to the riser stays walkable ground beside an obstacle.
  EXPECT_GT(TraversabilityAt(map, 1.97, 2.0), 0.0f);
  // Farther than the stride from the edge, both levels are flat again.
  EXPECT_FLOAT_EQ(TraversabilityAt(map, 1.5, 2.0), 1.0f);
  EXPECT_FLOAT_EQ(TraversabilityAt(map, 2.6, 2.0), 1.0f);
}

// Floor over [0, 4) x [0, 3) with a wall (1.5 m, 10 cm thick) along x = 2 that leaves a
// door of `door` metres centred on y = 1.5.
ElevationMap WallWithDoorMap(double door, const TerrainOptions& options) {
  std::vector<Eigen::Vector3f> cloud;
  AddFloor(cloud, 0, 4, 0, 3);
  AddBlock(cloud, 2, 2.1, 0, 1.5 - door / 2, 0.05, 1.5);
  AddBlock(cloud, 2, 2.1, 1.5 + door / 2, 3, 0.05, 1.5);
  ElevationMap map = BuildElevationMap(
      FilterOverhangs(cloud, options),
      AlignedGridCovering(Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(3.99, 2.99)), 0.05));
  ComputeTraversability(map, options);
  return map;
}

TEST(TraversabilityTest, WallsAreObstaclesThatLeaveTheFloorBesideThemWalkable) {
  const TerrainOptions options;
  const ElevationMap map = WallWithDoorMap(0.9, options);
  EXPECT_FLOAT_EQ(TraversabilityAt(map, 2.05, 0.5), 0.0f) << "the wall itself";
  EXPECT_FLOAT_EQ(TraversabilityAt(map, 1.85, 0.5), 1.0f) << "the floor 15 cm from the wall";
  // Across the 0.9 m door, the floor stays walkable between the frames.
  for (double y = 1.2; y <= 1.8; y += 0.05) {
    EXPECT_FLOAT_EQ(TraversabilityAt(map, 2.05, y), 1.0f) << "door at y = " << y;
  }
}

TEST(TraversabilityTest, WithoutTheObstacleRuleTheStrideWindowClosesTheDoor) {
  TerrainOptions plain;
  plain.obstacle_height = std::numeric_limits<double>::infinity();
  const ElevationMap map = WallWithDoorMap(0.9, plain);
  EXPECT_FLOAT_EQ(TraversabilityAt(map, 2.05, 1.3), 0.0f);
  EXPECT_FLOAT_EQ(TraversabilityAt(map, 1.85, 0.5), 0.0f);
}

TEST(TraversabilityTest, UnknownCellsStayUnknownAndCostNothing) {
  std::vector<Eigen::Vector3f> cloud;
  AddFloor(cloud, 0, 1, 0, 2);
  AddFloor(cloud, 1.5, 2, 0, 2);  // a 50 cm unobserved strip between x = 1 and 1.5
  ElevationMap map = BuildElevationMap(
      cloud, AlignedGridCovering(Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(1.99, 1.99)), 0.05));
  ComputeTraversability(map, TerrainOptions());
  EXPECT_TRUE(std::isnan(TraversabilityAt(map, 1.2, 1.0)));
  const Eigen::Vector2i gap = map.grid.CellOf(1.2, 1.0);
  EXPECT_TRUE(std::isnan(map.elevation[map.grid.Index(gap.x(), gap.y())]));
  EXPECT_FLOAT_EQ(TraversabilityAt(map, 0.99, 1.0), 1.0f);
}

// Brute-force t of one cell: every known cell with centre within the stride.
float BruteForce(const ElevationMap& map, int col, int row, const TerrainOptions& options) {
  const float e = map.elevation[map.grid.Index(col, row)];
  if (std::isnan(e)) return kUnknown;
  const Eigen::Vector2d c = map.grid.CenterOf(col, row);
  float h_max = 0;
  for (int r = 0; r < map.grid.height; ++r)
    for (int k = 0; k < map.grid.width; ++k) {
      const float o = map.elevation[map.grid.Index(k, r)];
      if (std::isnan(o) || (map.grid.CenterOf(k, r) - c).norm() > options.stride + 1e-9) continue;
      h_max = std::max(h_max, std::abs(o - e));
    }
  return 1.0f - std::min(h_max / static_cast<float>(options.max_step), 1.0f);
}

ElevationMap RandomMap(int width, int height, unsigned seed) {
  ElevationMap map;
  map.grid.origin = {-1.0, 2.0};
  map.grid.width = width;
  map.grid.height = height;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> z(0.0f, 0.3f);
  std::bernoulli_distribution hole(0.2);
  for (int64_t i = 0; i < map.grid.cell_count(); ++i) map.elevation.push_back(hole(rng) ? kUnknown : z(rng));
  return map;
}

TEST(TraversabilityTest, StrideWindowMatchesBruteForceEverywhereIncludingEdges) {
  TerrainOptions options;
  options.stride = 0.23;  // not a whole number of cells
  // The brute force is the paper's plain rule; the obstacle rule has its own tests above.
  options.obstacle_height = std::numeric_limits<double>::infinity();
  ElevationMap map = RandomMap(37, 23, 7);
  ComputeTraversability(map, options);
  for (int row = 0; row < map.grid.height; ++row)
    for (int col = 0; col < map.grid.width; ++col) {
      const float expected = BruteForce(map, col, row, options);
      const float got = map.traversability[map.grid.Index(col, row)];
      if (std::isnan(expected)) {
        EXPECT_TRUE(std::isnan(got)) << col << "," << row;
      } else {
        EXPECT_FLOAT_EQ(got, expected) << col << "," << row;
      }
    }
}

TEST(TraversabilityTest, WindowedComputationEqualsFullOnItsCells) {
  TerrainOptions options;
  ElevationMap full = RandomMap(60, 50, 3);
  ComputeTraversability(full, options);
  ElevationMap part = full;
  std::fill(part.traversability.begin(), part.traversability.end(), -1.0f);
  ComputeTraversabilityInWindow(part, options, 5, 40, 30, 60);  // runs past the top edge
  for (int row = 0; row < 50; ++row)
    for (int col = 0; col < 60; ++col) {
      const int64_t i = full.grid.Index(col, row);
      const bool inside = col >= 5 && col < 30 && row >= 40;
      if (!inside) {
        EXPECT_EQ(part.traversability[i], -1.0f);
      } else if (std::isnan(full.traversability[i])) {
        EXPECT_TRUE(std::isnan(part.traversability[i]));
      } else {
        EXPECT_EQ(part.traversability[i], full.traversability[i]);
      }
    }
}

TEST(TraversabilityTest, OptionsValidateRejectsNonsense) {
  TerrainOptions options;
  EXPECT_EQ(options.Validate(), "");
  options.max_step = 0;
  EXPECT_NE(options.Validate(), "");
}

}  // namespace
}  // namespace exomap::core::terrain
