#include "core/terrain/elevation_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/terrain/grid_lattice.h"

namespace exomap::core::terrain {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// out[i] = max (or min, with Better = std::less) of in[i - w .. i + w], clipped to the
// row; van Herk / Gil-Werman, three comparisons per element whatever w is.
template <typename Better>
void SlidingExtremum(const float* in, int n, int w, float* out, std::vector<float>& prefix,
                     std::vector<float>& suffix, Better better, float identity) {
  const int block = 2 * w + 1;
  const int padded = n + 2 * w;
  const int total = (padded + block - 1) / block * block;
  prefix.assign(total, identity);
  suffix.assign(total, identity);
  auto at = [&](int k) { return (k >= w && k < w + n) ? in[k - w] : identity; };
  for (int start = 0; start < total; start += block) {
    float running = identity;
    for (int k = start; k < start + block; ++k) {
      const float v = at(k);
      running = better(v, running) ? v : running;
      prefix[k] = running;
    }
    running = identity;
    for (int k = start + block - 1; k >= start; --k) {
      const float v = at(k);
      running = better(v, running) ? v : running;
      suffix[k] = running;
    }
  }
  // The window of output i is padded positions [i, i + 2w].
  for (int i = 0; i < n; ++i) {
    const float a = suffix[i], b = prefix[i + 2 * w];
    out[i] = better(a, b) ? a : b;
  }
}

// Largest and smallest known elevation within a disc of `radius_cells` around each cell
// (cell centres at most radius apart), for a width x height grid. Unknown (NaN) cells are
// skipped; a cell with no known neighbour gets -inf / +inf.
void DiscExtrema(const std::vector<float>& elevation, int width, int height, double radius_cells,
                 std::vector<float>* max_out, std::vector<float>* min_out) {
  const int64_t n = static_cast<int64_t>(width) * height;
  std::vector<float> as_max(n), as_min(n);
  for (int64_t i = 0; i < n; ++i) {
    const bool known = !std::isnan(elevation[i]);
    as_max[i] = known ? elevation[i] : -kInf;
    as_min[i] = known ? elevation[i] : kInf;
  }
  max_out->assign(n, -kInf);
  min_out->assign(n, kInf);
  const int reach = static_cast<int>(std::floor(radius_cells + 1e-9));
  std::vector<float> row_max(n), row_min(n), prefix, suffix;
  int last_w = -1;
  // Row offsets dy and -dy share one half-width; distinct widths are computed once each.
  for (int dy = reach; dy >= 0; --dy) {
    const int w = static_cast<int>(std::floor(std::sqrt(radius_cells * radius_cells - dy * dy) + 1e-9));
    if (w != last_w) {
      for (int row = 0; row < height; ++row) {
        const int64_t o = static_cast<int64_t>(row) * width;
        SlidingExtremum(&as_max[o], width, w, &row_max[o], prefix, suffix, std::greater<float>(), -kInf);
        SlidingExtremum(&as_min[o], width, w, &row_min[o], prefix, suffix, std::less<float>(), kInf);
      }
      last_w = w;
    }
    for (int sign : {1, -1}) {
      if (dy == 0 && sign < 0) break;
      const int shift = sign * dy;
      for (int row = std::max(0, -shift); row < std::min(height, height - shift); ++row) {
        const float* src_max = &row_max[static_cast<int64_t>(row + shift) * width];
        const float* src_min = &row_min[static_cast<int64_t>(row + shift) * width];
        float* dst_max = &(*max_out)[static_cast<int64_t>(row) * width];
        float* dst_min = &(*min_out)[static_cast<int64_t>(row) * width];
        for (int col = 0; col < width; ++col) {
          dst_max[col] = std::max(dst_max[col], src_max[col]);
          dst_min[col] = std::min(dst_min[col], src_min[col]);
        }
      }
    }
  }
}

}  // namespace

GridGeometry AlignedGridCovering(const Eigen::AlignedBox2d& box, double cell) {
  GridGeometry grid;
  grid.resolution = cell;
  if (box.isEmpty()) return grid;
  const int64_t ix0 = LatticeIndex(box.min().x(), cell), iy0 = LatticeIndex(box.min().y(), cell);
  const int64_t ix1 = LatticeIndex(box.max().x(), cell), iy1 = LatticeIndex(box.max().y(), cell);
  grid.origin = {static_cast<double>(ix0) * cell, static_cast<double>(iy0) * cell};
  grid.width = static_cast<int>(ix1 - ix0 + 1);
  grid.height = static_cast<int>(iy1 - iy0 + 1);
  return grid;
}

ElevationMap BuildElevationMap(const std::vector<Eigen::Vector3f>& ground_points,
                               const GridGeometry& grid) {
  CellAccumulator sums(grid);
  sums.Add(ground_points);
  ElevationMap map;
  map.grid = grid;
  map.elevation = sums.Means();
  map.traversability.assign(grid.cell_count(), kUnknown);
  return map;
}

void ComputeTraversability(ElevationMap& map, const TerrainOptions& options) {
  ComputeTraversabilityInWindow(map, options, 0, 0, map.grid.width, map.grid.height);
}

void ComputeTraversabilityInWindow(ElevationMap& map, const TerrainOptions& options, int col0,
                                   int row0, int col1, int row1) {
  const GridGeometry& grid = map.grid;
  map.traversability.resize(grid.cell_count(), kUnknown);
  col0 = std::max(col0, 0);
  row0 = std::max(row0, 0);
  col1 = std::min(col1, grid.width);
  row1 = std::min(row1, grid.height);
  if (col0 >= col1 || row0 >= row1) return;
  // Work on the window grown by two strides: every neighbour a written cell needs is in,
  // and so is every neighbour of those that decides whether they are obstacles.
  const double radius_cells = options.stride / grid.resolution;
  const int reach = 2 * static_cast<int>(std::floor(radius_cells + 1e-9));
  const int c0 = std::max(col0 - reach, 0), r0 = std::max(row0 - reach, 0);
  const int c1 = std::min(col1 + reach, grid.width), r1 = std::min(row1 + reach, grid.height);
  const int w = c1 - c0, h = r1 - r0;
  std::vector<float> local(static_cast<int64_t>(w) * h);
  for (int row = 0; row < h; ++row) {
    std::copy_n(&map.elevation[grid.Index(c0, r0 + row)], w, &local[static_cast<int64_t>(row) * w]);
  }
  std::vector<float> highest, lowest;
  DiscExtrema(local, w, h, radius_cells, &highest, &lowest);
  // Obstacles leave the ground layer, so the ground beside them keeps its own h_max.
  std::vector<uint8_t> obstacle(local.size(), 0);
  const float obstacle_height = static_cast<float>(options.obstacle_height);
  for (size_t li = 0; li < local.size(); ++li) {
    if (!std::isnan(local[li]) && local[li] - lowest[li] > obstacle_height) {
      obstacle[li] = 1;
      local[li] = kUnknown;
    }
  }
  DiscExtrema(local, w, h, radius_cells, &highest, &lowest);
  const float max_step = static_cast<float>(options.max_step);
  for (int row = row0; row < row1; ++row) {
    for (int col = col0; col < col1; ++col) {
      const int64_t i = grid.Index(col, row);
      const int64_t li = static_cast<int64_t>(row - r0) * w + (col - c0);
      const float e = map.elevation[i];
      if (std::isnan(e)) {
        map.traversability[i] = kUnknown;
        continue;
      }
      if (obstacle[li]) {
        map.traversability[i] = 0.0f;
        continue;
      }
      const float h_max = std::max(highest[li] - e, e - lowest[li]);
      map.traversability[i] = 1.0f - std::min(h_max / max_step, 1.0f);
    }
  }
}

}  // namespace exomap::core::terrain
