// Turning map-frame points and regions into cells of a grid is defined for any double: huge
// regions give the whole grid, regions beside it none, NaN and infinite ones are refused.

#include "core/terrain/elevation_map.h"

#include <gtest/gtest.h>

#include <limits>

namespace exomap::core::terrain {
namespace {

// 40 x 30 cells of 0.05 m from (-1, 2): x in [-1, 1), y in [2, 3.5).
GridGeometry SmallGrid() {
  GridGeometry g;
  g.origin = {-1.0, 2.0};
  g.resolution = 0.05;
  g.width = 40;
  g.height = 30;
  return g;
}

TEST(ElevationMapTest, CellOfFarPointsSaturatesOutsideTheGrid) {
  const GridGeometry g = SmallGrid();
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector2i far_low = g.CellOf(-1e9, -1e9);  // 2e10 cells away: more than an int
  const Eigen::Vector2i far_high = g.CellOf(1e9, inf);
  EXPECT_EQ(far_low, Eigen::Vector2i(-GridGeometry::kFarCells, -GridGeometry::kFarCells));
  EXPECT_EQ(far_high, Eigen::Vector2i(GridGeometry::kFarCells, GridGeometry::kFarCells));
  EXPECT_FALSE(g.Contains(far_low.x(), far_low.y()));
  EXPECT_FALSE(g.Contains(far_high.x(), far_high.y()));
  const Eigen::Vector2i nan = g.CellOf(std::nan(""), 2.5);
  EXPECT_FALSE(g.Contains(nan.x(), nan.y()));
  EXPECT_EQ(g.CellOf(-0.975, 2.025), Eigen::Vector2i(0, 0));  // near points are unchanged
}

TEST(ElevationMapTest, AHugeRegionIsTheWholeGrid) {
  const GridGeometry g = SmallGrid();
  StatusOr<CellWindow> w = CellsOverlapping(g, {-1e9, -1e9}, {1e9, 1e9});
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  EXPECT_EQ(w->col, 0);
  EXPECT_EQ(w->row, 0);
  EXPECT_EQ(w->cols, 40);
  EXPECT_EQ(w->rows, 30);
  const double big = std::numeric_limits<double>::max();
  StatusOr<CellWindow> widest = CellsOverlapping(g, {-big, -big}, {big, big});
  ASSERT_TRUE(widest.ok());
  EXPECT_EQ(widest->cell_count(), g.cell_count());
}

TEST(ElevationMapTest, ARegionIsClippedToTheGrid) {
  const GridGeometry g = SmallGrid();
  // x from -0.96 (col 0) to 1e9 (beyond col 39), y from 2.51 (row 10) to 2.59 (row 11).
  StatusOr<CellWindow> w = CellsOverlapping(g, {-0.96, 2.51}, {1e9, 2.59});
  ASSERT_TRUE(w.ok());
  EXPECT_EQ(w->col, 0);
  EXPECT_EQ(w->row, 10);
  EXPECT_EQ(w->cols, 40);
  EXPECT_EQ(w->rows, 2);
}

TEST(ElevationMapTest, ARegionBesideTheGridHasNoCells) {
  const GridGeometry g = SmallGrid();
  for (const auto& [min, max] : {std::pair<Eigen::Vector2d, Eigen::Vector2d>{{10, 10}, {11, 11}},
                                 {{1e9, -1e9}, {2e9, 1e9}},    // right of the grid
                                 {{-2e9, -1e9}, {-1e9, 1e9}},  // left of it
                                 {{-1e9, 3.6}, {1e9, 1e9}}}) {  // above it
    StatusOr<CellWindow> w = CellsOverlapping(g, min, max);
    ASSERT_TRUE(w.ok()) << min.transpose() << " .. " << max.transpose();
    EXPECT_EQ(w->cell_count(), 0) << min.transpose() << " .. " << max.transpose();
  }
}

TEST(ElevationMapTest, NanAndInfiniteRegionsAreRefused) {
  const GridGeometry g = SmallGrid();
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  for (const auto& [min, max] : {std::pair<Eigen::Vector2d, Eigen::Vector2d>{{nan, 0}, {1, 1}},
                                 {{0, 0}, {1, nan}},
                                 {{-inf, -inf}, {inf, inf}},
                                 {{0, 0}, {inf, 1}}}) {
    StatusOr<CellWindow> w = CellsOverlapping(g, min, max);
    ASSERT_FALSE(w.ok()) << min.transpose() << " .. " << max.transpose();
    EXPECT_EQ(w.status().code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(w.status().message(), "region corners must be finite numbers");
  }
  StatusOr<CellWindow> inverted = CellsOverlapping(g, {1, 1}, {0, 0});
  ASSERT_FALSE(inverted.ok());
  EXPECT_EQ(inverted.status().message(), "region must have min_x <= max_x and min_y <= max_y");
}

}  // namespace
}  // namespace exomap::core::terrain
