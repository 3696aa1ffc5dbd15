#pragma once
// A 2.5D grid over the map frame's x-y plane: elevation and traversability per cell
// (paper Sec. III-C). The shared data type between terrain (which fills it), planning
// (which reads it) and the server (which stores, sends and exports it).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/common/status.h"

namespace exomap::core::terrain {

// Row-major grid: cell (col, row) covers
// [origin.x + col * resolution, origin.x + (col + 1) * resolution) in x, likewise in y.
struct GridGeometry {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // map-frame x-y of cell (0, 0)'s corner
  double resolution = 0.05;                          // metres per cell
  int width = 0;                                     // columns (x)
  int height = 0;                                    // rows (y)

  int64_t cell_count() const { return static_cast<int64_t>(width) * height; }
  bool Contains(int col, int row) const { return col >= 0 && row >= 0 && col < width && row < height; }
  int64_t Index(int col, int row) const { return static_cast<int64_t>(row) * width + col; }
  // The cell holding map-frame point (x, y); may lie outside the grid (check Contains).
  // Defined for any double: a point more than kFarCells cells away (or infinitely far) gets
  // the cell kFarCells away on its side, and NaN gets -1, outside the grid.
  Eigen::Vector2i CellOf(double x, double y) const {
    return {AxisCell((x - origin.x()) / resolution), AxisCell((y - origin.y()) / resolution)};
  }
  // The map-frame x-y of a cell's centre.
  Eigen::Vector2d CenterOf(int col, int row) const {
    return {origin.x() + (col + 0.5) * resolution, origin.y() + (row + 0.5) * resolution};
  }
  bool operator==(const GridGeometry& other) const = default;

  // How far from the origin, in cells, CellOf saturates: far enough beyond any grid, near
  // enough that sums and differences of two cells still fit in an int.
  static constexpr int kFarCells = 1 << 28;

 private:
  // floor(cells) clamped to [-kFarCells, kFarCells] before the conversion to int; -1 for NaN.
  static int AxisCell(double cells) {
    if (std::isnan(cells)) return -1;
    return static_cast<int>(std::floor(std::clamp(cells, -double{kFarCells}, double{kFarCells})));
  }
};

// A rectangle of whole cells of a grid: columns [col, col + cols), rows [row, row + rows).
struct CellWindow {
  int col = 0;
  int row = 0;
  int cols = 0;
  int rows = 0;
  int64_t cell_count() const { return static_cast<int64_t>(cols) * rows; }
};

// The window of `grid`'s cells that overlap the x-y box [min, max]. The box is clamped to the
// grid's extent in double before any conversion to int, so a box far larger than the map
// gives the whole grid and a box beside it an empty window (cell_count() 0).
// kInvalidArgument when a corner is NaN or infinite, or min exceeds max.
StatusOr<CellWindow> CellsOverlapping(const GridGeometry& grid, const Eigen::Vector2d& min,
                                      const Eigen::Vector2d& max);

constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();

// Layers of one grid; each vector has grid.cell_count() entries, NaN (kUnknown) where no
// ground was observed.
struct ElevationMap {
  GridGeometry grid;
  std::vector<float> elevation;       // mean ground z per cell, metres (map frame)
  std::vector<float> traversability;  // t = 1 - min(h_max / h*, 1), in [0, 1]

  bool IsKnown(int64_t index) const { return !std::isnan(elevation[index]); }
};

}  // namespace exomap::core::terrain
