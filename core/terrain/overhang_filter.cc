#include "core/terrain/overhang_filter.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace exomap::core::terrain {
namespace {

// Per x-y cell state of the upward sweep: the z of the last point kept, or "closed" once a
// gap above the lowest cluster was seen. A cell not yet seen has no state.
struct ColumnState {
  float last_z = 0;
  bool closed = false;
};

constexpr int64_t kMaxDenseCells = 8'000'000;

// The cells of one resolution over the survivors' x-y extent: a dense array when small
// enough, a hash map otherwise. Cell (ix, iy) is the lattice cell floor(x / r), floor(y / r).
class ColumnGrid {
 public:
  ColumnGrid(int64_t ix0, int64_t iy0, int64_t nx, int64_t ny)
      : ix0_(ix0), iy0_(iy0), nx_(nx), dense_(nx * ny <= kMaxDenseCells) {
    if (dense_) {
      seen_.assign(nx * ny, 0);
      cells_.resize(nx * ny);
    }
  }
  // Returns the cell's state and whether it was seen before.
  ColumnState& At(int64_t ix, int64_t iy, bool* seen_before) {
    const int64_t index = (iy - iy0_) * nx_ + (ix - ix0_);
    if (dense_) {
      *seen_before = seen_[index] != 0;
      seen_[index] = 1;
      return cells_[index];
    }
    auto [it, inserted] = sparse_.try_emplace(index);
    *seen_before = !inserted;
    return it->second;
  }

 private:
  int64_t ix0_, iy0_, nx_;
  bool dense_;
  std::vector<uint8_t> seen_;
  std::vector<ColumnState> cells_;
  std::unordered_map<int64_t, ColumnState> sparse_;
};

// A point during the sweep: its coordinates (read sequentially) and its input index.
struct SweepPoint {
  float x, y, z;
  uint32_t index;
};

// One pass at resolution `r` over `sweep` (ascending z): keeps, per cell, the points up
// to the first gap larger than `gap`, compacting `sweep` in place (order preserved).
void KeepLowestClusters(std::vector<SweepPoint>& sweep, double r, double gap) {
  if (sweep.empty()) return;
  int64_t ix0 = std::numeric_limits<int64_t>::max(), iy0 = ix0;
  int64_t ix1 = std::numeric_limits<int64_t>::min(), iy1 = ix1;
  std::vector<int64_t> ix(sweep.size()), iy(sweep.size());
  for (size_t k = 0; k < sweep.size(); ++k) {
    ix[k] = static_cast<int64_t>(std::floor(static_cast<double>(sweep[k].x) / r));
    iy[k] = static_cast<int64_t>(std::floor(static_cast<double>(sweep[k].y) / r));
    ix0 = std::min(ix0, ix[k]);
    iy0 = std::min(iy0, iy[k]);
    ix1 = std::max(ix1, ix[k]);
    iy1 = std::max(iy1, iy[k]);
  }
  ColumnGrid grid(ix0, iy0, ix1 - ix0 + 1, iy1 - iy0 + 1);
  const float gap_f = static_cast<float>(gap);
  size_t out = 0;
  for (size_t k = 0; k < sweep.size(); ++k) {
    const float z = sweep[k].z;
    bool seen = false;
    ColumnState& column = grid.At(ix[k], iy[k], &seen);
    if (seen) {
      if (column.closed) continue;
      if (z - column.last_z > gap_f) {
        column.closed = true;
        continue;
      }
    }
    column.last_z = z;
    sweep[out++] = sweep[k];
  }
  sweep.resize(out);
}

}  // namespace

std::vector<Eigen::Vector3f> FilterOverhangs(const std::vector<Eigen::Vector3f>& points,
                                             const TerrainOptions& options) {
  std::vector<SweepPoint> sweep;
  sweep.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    if (p.allFinite()) sweep.push_back({p.x(), p.y(), p.z(), static_cast<uint32_t>(i)});  // NaN is never ground
  }
  // Ascending z, ties by index: each pass then walks every column upwards.
  std::sort(sweep.begin(), sweep.end(), [](const SweepPoint& a, const SweepPoint& b) {
    return a.z < b.z || (a.z == b.z && a.index < b.index);
  });
  for (double r : options.overhang_resolutions) KeepLowestClusters(sweep, r, options.height_gap);
  std::vector<uint8_t> keep(points.size(), 0);
  for (const SweepPoint& p : sweep) keep[p.index] = 1;
  std::vector<Eigen::Vector3f> survivors;
  survivors.reserve(sweep.size());
  for (size_t i = 0; i < points.size(); ++i) {
    if (keep[i]) survivors.push_back(points[i]);
  }
  return survivors;
}

double OverhangInfluenceRadius(const TerrainOptions& options) {
  double sum = 0;
  for (double r : options.overhang_resolutions) sum += r;
  return sum * std::sqrt(2.0);
}

}  // namespace exomap::core::terrain
