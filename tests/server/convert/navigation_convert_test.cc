#include "api/navigation_convert.h"

#include <gtest/gtest.h>

#include <cmath>

namespace exomap::api {
namespace {

using core::terrain::ElevationMap;

// A 4 x 3 grid at 0.5 m from (-1, 2); elevation = index, traversability = index / 100,
// cell 5 unknown.
ElevationMap SmallMap() {
  ElevationMap map;
  map.grid.origin = {-1.0, 2.0};
  map.grid.resolution = 0.5;
  map.grid.width = 4;
  map.grid.height = 3;
  for (int i = 0; i < 12; ++i) {
    map.elevation.push_back(i == 5 ? core::terrain::kUnknown : static_cast<float>(i));
    map.traversability.push_back(i == 5 ? core::terrain::kUnknown : i / 100.0f);
  }
  return map;
}

TEST(NavigationConvertTest, WholeMapSurvivesTheRoundTripWithItsUnknownCells) {
  const ElevationMap map = SmallMap();
  v1::GetElevationMapResponse proto;
  ToProto(map, WholeGrid(map.grid), &proto);
  auto back = FromProto(proto);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->grid, map.grid);
  for (int i = 0; i < 12; ++i) {
    if (i == 5) {
      EXPECT_TRUE(std::isnan(back->elevation[i]) && std::isnan(back->traversability[i]));
    } else {
      EXPECT_EQ(back->elevation[i], map.elevation[i]);
      EXPECT_EQ(back->traversability[i], map.traversability[i]);
    }
  }
}

TEST(NavigationConvertTest, WindowIsClippedToTheGridAndKeepsItsOwnOrigin) {
  const ElevationMap map = SmallMap();
  // x from -0.6 (col 0) to 5 (beyond col 3), y from 2.6 (row 1) to 2.9 (row 1).
  const CellWindow window = core::terrain::CellsOverlapping(map.grid, {-0.6, 2.6}, {5.0, 2.9}).value();
  EXPECT_EQ(window.col, 0);
  EXPECT_EQ(window.row, 1);
  EXPECT_EQ(window.cols, 4);
  EXPECT_EQ(window.rows, 1);
  v1::GetElevationMapResponse proto;
  ToProto(map, window, &proto);
  auto part = FromProto(proto);
  ASSERT_TRUE(part.ok());
  EXPECT_DOUBLE_EQ(part->grid.origin.y(), 2.5);
  EXPECT_EQ(part->elevation[0], 4.0f);  // cell (0, 1) of the source
  EXPECT_EQ(core::terrain::CellsOverlapping(map.grid, {10, 10}, {11, 11}).value().cell_count(), 0);
}

TEST(NavigationConvertTest, MismatchedLayersAreRejected) {
  v1::GetElevationMapResponse proto;
  ToProto(SmallMap(), WholeGrid(SmallMap().grid), &proto);
  proto.mutable_traversability()->RemoveLast();
  EXPECT_EQ(FromProto(proto).status().code(), core::StatusCode::kInvalidArgument);
  v1::Region inverted = ToRegionProto({1, 1}, {0, 2});
  Eigen::Vector2d min, max;
  EXPECT_FALSE(FromProto(inverted, &min, &max).ok());
}

}  // namespace
}  // namespace exomap::api
