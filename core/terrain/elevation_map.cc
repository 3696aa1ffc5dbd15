#include "core/terrain/elevation_map.h"

#include <string>

namespace exomap::core::terrain {
namespace {

// floor(v) for v clamped in double to [-1, cells] (NaN: -1), so that the conversion to int
// is defined for any v.
int ClampedCell(double v, int cells) {
  const double clamped = v >= -1.0 ? std::min(v, static_cast<double>(cells)) : -1.0;
  return static_cast<int>(std::floor(clamped));
}

// The cells [*first, *last] of an axis of `cells` cells that the interval [lo, hi] (in cells
// from the origin) overlaps; *first > *last when it misses them.
void AxisCells(double lo, double hi, int cells, int* first, int* last) {
  *first = std::max(0, ClampedCell(lo, cells));
  *last = std::min(cells - 1, ClampedCell(hi, cells));
}

}  // namespace

StatusOr<CellWindow> CellsOverlapping(const GridGeometry& grid, const Eigen::Vector2d& min,
                                      const Eigen::Vector2d& max) {
  if (!min.allFinite() || !max.allFinite()) {
    return InvalidArgument("region corners must be finite numbers");
  }
  if (min.x() > max.x() || min.y() > max.y()) {
    return InvalidArgument("region must have min_x <= max_x and min_y <= max_y");
  }
  const Eigen::Vector2d lo = (min - grid.origin) / grid.resolution;
  const Eigen::Vector2d hi = (max - grid.origin) / grid.resolution;
  int col0, col1, row0, row1;
  AxisCells(lo.x(), hi.x(), grid.width, &col0, &col1);
  AxisCells(lo.y(), hi.y(), grid.height, &row0, &row1);
  if (col1 < col0 || row1 < row0) return CellWindow{};
  return CellWindow{col0, row0, col1 - col0 + 1, row1 - row0 + 1};
}

}  // namespace exomap::core::terrain
