#pragma once
// Internal to core/terrain: cell indices on the map-wide lattice of multiples of the cell
// size, so that grids of different extent bin every point into the same cell.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/terrain/elevation_map.h"

namespace exomap::core::terrain {

// The lattice index floor(v / cell).
inline int64_t LatticeIndex(double v, double cell) {
  return static_cast<int64_t>(std::floor(v / cell));
}

// The lattice index of a grid's column 0 (or row 0).
inline int64_t OriginIndex(double origin, double cell) {
  return static_cast<int64_t>(std::llround(origin / cell));
}

// Sums and counts of point heights per cell of one grid; points outside are ignored.
class CellAccumulator {
 public:
  explicit CellAccumulator(const GridGeometry& grid)
      : grid_(grid),
        ox_(OriginIndex(grid.origin.x(), grid.resolution)),
        oy_(OriginIndex(grid.origin.y(), grid.resolution)),
        sum_(grid.cell_count(), 0.0),
        count_(grid.cell_count(), 0) {}

  // The grid index of the cell holding (x, y), or -1 when outside.
  int64_t IndexOf(float x, float y) const {
    const int64_t col = LatticeIndex(x, grid_.resolution) - ox_;
    const int64_t row = LatticeIndex(y, grid_.resolution) - oy_;
    if (col < 0 || row < 0 || col >= grid_.width || row >= grid_.height) return -1;
    return row * grid_.width + col;
  }
  void Add(const std::vector<Eigen::Vector3f>& points) {
    for (const Eigen::Vector3f& p : points) {
      const int64_t i = IndexOf(p.x(), p.y());
      if (i < 0) continue;
      sum_[i] += p.z();
      ++count_[i];
    }
  }
  // Mean z per cell, NaN where no point fell.
  std::vector<float> Means() const {
    std::vector<float> means(sum_.size(), kUnknown);
    for (size_t i = 0; i < sum_.size(); ++i) {
      if (count_[i] > 0) means[i] = static_cast<float>(sum_[i] / count_[i]);
    }
    return means;
  }
  const std::vector<double>& sums() const { return sum_; }
  const std::vector<int32_t>& counts() const { return count_; }

 private:
  GridGeometry grid_;
  int64_t ox_, oy_;
  std::vector<double> sum_;
  std::vector<int32_t> count_;
};

}  // namespace exomap::core::terrain
