#pragma once
// A 2.5D grid over the map frame's x-y plane: elevation and traversability per cell
// (paper Sec. III-C). The shared data type between terrain (which fills it), planning
// (which reads it) and the server (which stores, sends and exports it).

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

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
  Eigen::Vector2i CellOf(double x, double y) const {
    return {static_cast<int>(std::floor((x - origin.x()) / resolution)),
            static_cast<int>(std::floor((y - origin.y()) / resolution))};
  }
  // The map-frame x-y of a cell's centre.
  Eigen::Vector2d CenterOf(int col, int row) const {
    return {origin.x() + (col + 0.5) * resolution, origin.y() + (row + 0.5) * resolution};
  }
  bool operator==(const GridGeometry& other) const = default;
};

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
