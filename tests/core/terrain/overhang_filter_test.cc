// The overhang filter on known indoor geometry: table tops, ceilings and door frames must
// leave no heights above the floor, and the floor itself must survive.

#include "core/terrain/overhang_filter.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/terrain/elevation_builder.h"
#include "tests/core/terrain/scene.h"

namespace exomap::core::terrain {
namespace {

using testing::AddBlock;
using testing::AddFloor;
using testing::AddPlate;

Eigen::AlignedBox2d Box(double x0, double y0, double x1, double y1) {
  return Eigen::AlignedBox2d(Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y1));
}

// Elevation of the filtered cloud on a 5 cm grid over [0, 4) x [0, 4).
ElevationMap FilteredElevation(const std::vector<Eigen::Vector3f>& cloud) {
  TerrainOptions options;
  return BuildElevationMap(FilterOverhangs(cloud, options), AlignedGridCovering(Box(0, 0, 3.99, 3.99), 0.05));
}

// True when x-y lies inside any of the boxes.
bool InAny(const std::vector<Eigen::AlignedBox2d>& boxes, const Eigen::Vector2d& p) {
  return std::any_of(boxes.begin(), boxes.end(), [&p](const auto& b) { return b.contains(p); });
}

// The highest elevation among known cells outside `excluded`, and the count of unknown cells.
std::pair<float, int> HighestOutside(const ElevationMap& map, const std::vector<Eigen::AlignedBox2d>& excluded) {
  float highest = -1e9f;
  int unknown = 0;
  for (int row = 0; row < map.grid.height; ++row)
    for (int col = 0; col < map.grid.width; ++col) {
      if (InAny(excluded, map.grid.CenterOf(col, row))) continue;
      const float e = map.elevation[map.grid.Index(col, row)];
      if (std::isnan(e)) ++unknown;
      else highest = std::max(highest, e);
    }
  return {highest, unknown};
}

TEST(OverhangFilterTest, FloorAloneSurvivesWhole) {
  std::vector<Eigen::Vector3f> cloud;
  AddFloor(cloud, 0, 4, 0, 4);
  EXPECT_EQ(FilterOverhangs(cloud, TerrainOptions()).size(), cloud.size());
}

TEST(OverhangFilterTest, TableTopLeavesNoFalseHeight) {
  std::vector<Eigen::Vector3f> cloud;
  AddFloor(cloud, 0, 4, 0, 4);
  AddPlate(cloud, 1.5, 2.5, 1.5, 2.5, 0.75);  // table top
  std::vector<Eigen::AlignedBox2d> legs;
  for (double x : {1.5, 2.45})
    for (double y : {1.5, 2.45}) {
      AddBlock(cloud, x, x + 0.05, y, y + 0.05, 0.05, 0.75);
      legs.push_back(Box(x, y, x + 0.05, y + 0.05));
    }
  const ElevationMap map = FilteredElevation(cloud);
  const auto [highest, unknown] = HighestOutside(map, legs);
  EXPECT_LT(highest, 0.05f) << "table top left a height";
  EXPECT_EQ(unknown, 0);
  // The legs are real obstacles and stay.
  const Eigen::Vector2i leg = map.grid.CellOf(1.525, 1.525);
  EXPECT_GT(map.elevation[map.grid.Index(leg.x(), leg.y())], 0.2f);
}

TEST(OverhangFilterTest, CeilingAboveWalledRoomLeavesNoFalseHeight) {
  std::vector<Eigen::Vector3f> cloud;
  AddFloor(cloud, 0, 4, 0, 4);
  AddPlate(cloud, 0, 4, 0, 4, 2.5);  // ceiling
  AddBlock(cloud, 0, 4, 0, 0.1, 0.05, 2.5);  // walls, 10 cm thick, touching the ceiling
  AddBlock(cloud, 0, 4, 3.9, 4, 0.05, 2.5);
  AddBlock(cloud, 0, 0.1, 0, 4, 0.05, 2.5);
  AddBlock(cloud, 3.9, 4, 0, 4, 0.05, 2.5);
  const std::vector<Eigen::AlignedBox2d> walls = {Box(0, 0, 4, 0.1), Box(0, 3.9, 4, 4), Box(0, 0, 0.1, 4),
                                                  Box(3.9, 0, 4, 4)};
  const ElevationMap map = FilteredElevation(cloud);
  const auto [highest, unknown] = HighestOutside(map, walls);
  EXPECT_LT(highest, 0.05f) << "ceiling left a height";
  EXPECT_EQ(unknown, 0);
  const Eigen::Vector2i wall = map.grid.CellOf(0.025, 2.0);
  EXPECT_GT(map.elevation[map.grid.Index(wall.x(), wall.y())], 0.5f) << "walls must stay obstacles";
}

TEST(OverhangFilterTest, DoorFrameLintelLeavesNoFalseHeight) {
  std::vector<Eigen::Vector3f> cloud;
  AddFloor(cloud, 0, 4, 0, 4);
  // A wall across y = [2, 2.1) with a doorway x = [1.5, 2.4), lintel from 2.0 m up.
  AddBlock(cloud, 0, 1.5, 2.0, 2.1, 0.05, 2.5);
  AddBlock(cloud, 2.4, 4, 2.0, 2.1, 0.05, 2.5);
  AddBlock(cloud, 1.5, 2.4, 2.0, 2.1, 2.0, 2.5);
  const ElevationMap map = FilteredElevation(cloud);
  const auto [highest, unknown] = HighestOutside(map, {Box(0, 2.0, 1.5, 2.1), Box(2.4, 2.0, 4, 2.1)});
  EXPECT_LT(highest, 0.05f) << "lintel left a height in the doorway";
  EXPECT_EQ(unknown, 0);
}

TEST(OverhangFilterTest, StepSurvivesAsTerrain) {
  // A 30 cm platform seen as its surfaces (riser and top): all of it is terrain.
  std::vector<Eigen::Vector3f> cloud;
  AddFloor(cloud, 0, 2, 0, 4);
  AddBlock(cloud, 2, 2.05, 0, 4, 0.05, 0.3);
  AddPlate(cloud, 2, 4, 0, 4, 0.3);
  const ElevationMap map = FilteredElevation(cloud);
  const Eigen::Vector2i top = map.grid.CellOf(3.0, 2.0);
  EXPECT_NEAR(map.elevation[map.grid.Index(top.x(), top.y())], 0.325f, 1e-5);
  const Eigen::Vector2i floor = map.grid.CellOf(1.0, 2.0);
  EXPECT_NEAR(map.elevation[map.grid.Index(floor.x(), floor.y())], 0.025f, 1e-5);
}

TEST(OverhangFilterTest, InfluenceRadiusSumsTheCellDiagonals) {
  TerrainOptions options;
  options.overhang_resolutions = {0.4, 0.1};
  EXPECT_NEAR(OverhangInfluenceRadius(options), 0.5 * std::sqrt(2.0), 1e-12);
}

}  // namespace
}  // namespace exomap::core::terrain
