#include "core/terrain/merged_elevation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/stopwatch.h"
#include "core/terrain/elevation_builder.h"
#include "core/terrain/grid_lattice.h"
#include "core/terrain/overhang_filter.h"

namespace exomap::core::terrain {
namespace {

constexpr double kHuge = std::numeric_limits<double>::infinity();

// A rectangle of lattice cells, bounds included.
struct LatticeRange {
  int64_t x0, y0, x1, y1;
  bool Contains(int64_t x, int64_t y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

// One cluster's kept points in one cell: their z sum and count (the mean) and z extent.
struct ClusterCell {
  int64_t index;  // grid index
  double sum;
  int32_t count;
  float lowest, highest;
};

// The x-y box of the points (empty for none).
Eigen::AlignedBox2d XyBounds(const std::vector<Eigen::Vector3f>& points) {
  Eigen::AlignedBox2d box;
  for (const Eigen::Vector3f& p : points) box.extend(p.head<2>().cast<double>());
  return box;
}

// Points bucketed by 2 m x-y tiles (input order kept within a tile), so that cropping
// many cluster boxes visits only the tiles each box overlaps.
class TileIndex {
 public:
  explicit TileIndex(const std::vector<Eigen::Vector3f>& points) {
    for (const Eigen::Vector3f& p : points) {
      if (!p.allFinite()) continue;
      extent_.extend(Eigen::Vector2i(Tile(p.x()), Tile(p.y())));
    }
    if (extent_.isEmpty()) return;
    const Eigen::Vector2i size = extent_.sizes() + Eigen::Vector2i::Ones();
    width_ = size.x();
    tiles_.resize(static_cast<size_t>(size.x()) * size.y());
    for (uint32_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3f& p = points[i];
      if (!p.allFinite()) continue;
      tiles_[Slot(Tile(p.x()), Tile(p.y()))].push_back(i);
    }
  }
  // The points inside `box`; within any one tile (and so any grid cell) in input order.
  std::vector<Eigen::Vector3f> Crop(const std::vector<Eigen::Vector3f>& points,
                                    const Eigen::AlignedBox3d& box) const {
    std::vector<Eigen::Vector3f> inside;
    if (box.isEmpty() || extent_.isEmpty()) return inside;
    const int tx0 = std::max(TileOf(box.min().x()), extent_.min().x());
    const int ty0 = std::max(TileOf(box.min().y()), extent_.min().y());
    const int tx1 = std::min(TileOf(box.max().x()), extent_.max().x());
    const int ty1 = std::min(TileOf(box.max().y()), extent_.max().y());
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx)
        for (uint32_t i : tiles_[Slot(tx, ty)])
          if (box.contains(points[i].cast<double>())) inside.push_back(points[i]);
    return inside;
  }

 private:
  static constexpr double kTile = 2.0;
  static int Tile(float v) { return static_cast<int>(std::floor(v / kTile)); }
  static int TileOf(double v) {
    return static_cast<int>(std::clamp(std::floor(v / kTile), -1e9, 1e9));
  }
  size_t Slot(int tx, int ty) const {
    return static_cast<size_t>(ty - extent_.min().y()) * width_ + (tx - extent_.min().x());
  }
  Eigen::AlignedBox2i extent_;
  int width_ = 0;
  std::vector<std::vector<uint32_t>> tiles_;
};

// Every cluster's crop (limited to `limit` in x-y), overhang-filtered. With no clusters,
// the whole cloud (within `limit`) is one crop.
std::vector<std::vector<Eigen::Vector3f>> FilteredCrops(const std::vector<Eigen::Vector3f>& points,
                                                        const std::vector<PlaceCluster>& clusters,
                                                        const Eigen::AlignedBox2d& limit,
                                                        const TerrainOptions& options,
                                                        ElevationBuildReport* report) {
  std::vector<Eigen::AlignedBox3d> boxes;
  for (const PlaceCluster& c : clusters) boxes.push_back(c.bounds);
  if (clusters.empty()) boxes.emplace_back(Eigen::Vector3d::Constant(-kHuge), Eigen::Vector3d::Constant(kHuge));
  // One pass to the limit first, so each cluster scans only the points that can matter.
  std::vector<Eigen::Vector3f> within;
  const bool unlimited = limit.min().x() == -kHuge;
  if (!unlimited) {
    for (const Eigen::Vector3f& p : points)
      if (limit.contains(p.head<2>().cast<double>())) within.push_back(p);
  }
  const std::vector<Eigen::Vector3f>& candidates = unlimited ? points : within;
  const TileIndex tiles(candidates);
  std::vector<std::vector<Eigen::Vector3f>> crops;
  for (Eigen::AlignedBox3d box : boxes) {
    box.min().head<2>() = box.min().head<2>().cwiseMax(limit.min());
    box.max().head<2>() = box.max().head<2>().cwiseMin(limit.max());
    std::vector<Eigen::Vector3f> crop = tiles.Crop(candidates, box);
    if (crop.empty()) continue;
    report->clusters_used++;
    report->points_in += static_cast<int64_t>(crop.size());
    crops.push_back(FilterOverhangs(crop, options));
    report->points_kept += static_cast<int64_t>(crops.back().size());
  }
  return crops;
}

// One crop's per-cell sums over the cells of `grid` inside `range`, sorted by index.
std::vector<ClusterCell> CellsOf(const std::vector<Eigen::Vector3f>& crop, const GridGeometry& grid,
                                 const LatticeRange& range) {
  const CellAccumulator lattice(GridGeometry{grid.origin, grid.resolution, grid.width, grid.height});
  std::vector<std::pair<int64_t, float>> binned;
  binned.reserve(crop.size());
  for (const Eigen::Vector3f& p : crop) {
    if (!range.Contains(LatticeIndex(p.x(), grid.resolution), LatticeIndex(p.y(), grid.resolution)))
      continue;
    const int64_t i = lattice.IndexOf(p.x(), p.y());
    if (i >= 0) binned.emplace_back(i, p.z());
  }
  // Stable: equal cells keep input order, so sums are added in the same order every time.
  std::stable_sort(binned.begin(), binned.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<ClusterCell> cells;
  for (const auto& [index, z] : binned) {
    if (cells.empty() || cells.back().index != index) cells.push_back({index, 0.0, 0, z, z});
    ClusterCell& cell = cells.back();
    cell.sum += z;
    cell.count++;
    cell.lowest = std::min(cell.lowest, z);
    cell.highest = std::max(cell.highest, z);
  }
  return cells;
}

// The grid columns [col0, col1) and rows [row0, row1) that `range` covers.
struct GridWindow {
  int col0, row0, col1, row1;
  int width() const { return std::max(col1 - col0, 0); }
  int height() const { return std::max(row1 - row0, 0); }
};

GridWindow WindowOf(const LatticeRange& range, const GridGeometry& grid) {
  const int64_t ox = OriginIndex(grid.origin.x(), grid.resolution);
  const int64_t oy = OriginIndex(grid.origin.y(), grid.resolution);
  return {static_cast<int>(std::clamp<int64_t>(range.x0 - ox, 0, grid.width)),
          static_cast<int>(std::clamp<int64_t>(range.y0 - oy, 0, grid.height)),
          static_cast<int>(std::clamp<int64_t>(range.x1 - ox + 1, 0, grid.width)),
          static_cast<int>(std::clamp<int64_t>(range.y1 - oy + 1, 0, grid.height))};
}

// The elevation of a cell from its kept points: their mean, or their top when they rise
// more than obstacle_height from their lowest point and their mean stands max_step or more
// above it (to within a millimetre, float rounding). Such a cell holds a vertical face standing on its ground (a wall, a
// chair's side, what is left of a removed box), and the mean of its floor and face points
// can land just under obstacle_height: no obstacle but a step too high to take, which
// closes every cell within a stride (a walked path beside a chair, a corridor where a box
// stood). Its top makes it the obstacle it is. A face cell whose mean stays a step the
// body can take keeps it (so passages beside walls keep their width), as do floors, steps
// and ramps: the paper's mean.
float CellElevation(double sum, int64_t count, float lowest, float highest,
                    const TerrainOptions& options) {
  if (count == 0) return kUnknown;
  const float mean = static_cast<float>(sum / count);
  const bool tall_face = highest - lowest > options.obstacle_height;
  constexpr float kRounding = 1e-3f;  // metres
  if (tall_face && mean - lowest >= options.max_step - kRounding) return highest;
  return mean;
}

// Writes the merged elevation of every cell in `range` (and in the grid): per cell, the
// clusters whose means lie within height_gap of the lowest, their points taken together
// (CellElevation); unknown where no cluster saw the cell. Returns the number of cells
// written.
int64_t MergeCrops(const std::vector<std::vector<Eigen::Vector3f>>& crops, const LatticeRange& range,
                   const TerrainOptions& options, ElevationMap& map) {
  const GridGeometry& grid = map.grid;
  const GridWindow win = WindowOf(range, grid);
  const int64_t n = static_cast<int64_t>(win.width()) * win.height();
  if (n == 0) return 0;
  auto local = [&](int64_t grid_index) {
    const int64_t row = grid_index / grid.width, col = grid_index % grid.width;
    return (row - win.row0) * win.width() + (col - win.col0);
  };
  std::vector<std::vector<ClusterCell>> per_crop;
  for (const auto& crop : crops) per_crop.push_back(CellsOf(crop, grid, range));
  std::vector<float> lowest(n, std::numeric_limits<float>::infinity());
  for (const auto& cells : per_crop)
    for (const ClusterCell& c : cells) {
      float& low = lowest[local(c.index)];
      low = std::min(low, static_cast<float>(c.sum / c.count));
    }
  std::vector<double> sum(n, 0.0);
  std::vector<int64_t> count(n, 0);
  std::vector<float> bottom(n, std::numeric_limits<float>::infinity());
  std::vector<float> top(n, -std::numeric_limits<float>::infinity());
  for (const auto& cells : per_crop)
    for (const ClusterCell& c : cells) {
      const int64_t l = local(c.index);
      if (c.sum / c.count > lowest[l] + options.height_gap) continue;
      sum[l] += c.sum;
      count[l] += c.count;
      bottom[l] = std::min(bottom[l], c.lowest);
      top[l] = std::max(top[l], c.highest);
    }
  for (int row = win.row0; row < win.row1; ++row)
    for (int col = win.col0; col < win.col1; ++col) {
      const int64_t l = static_cast<int64_t>(row - win.row0) * win.width() + (col - win.col0);
      map.elevation[grid.Index(col, row)] =
          CellElevation(sum[l], count[l], bottom[l], top[l], options);
    }
  return n;
}


// The smallest grid on the lattice of `grid` that covers both `grid` and `box`.
GridGeometry GrownGrid(const GridGeometry& grid, const Eigen::AlignedBox2d& box) {
  if (box.isEmpty()) return grid;
  Eigen::AlignedBox2d all = box;
  if (grid.width > 0 && grid.height > 0) {
    all.extend(grid.CenterOf(0, 0));
    all.extend(grid.CenterOf(grid.width - 1, grid.height - 1));
  }
  return AlignedGridCovering(all, grid.resolution);
}

}  // namespace

ElevationMap ResampleToGrid(const ElevationMap& map, const GridGeometry& grid) {
  ElevationMap out;
  out.grid = grid;
  out.elevation.assign(grid.cell_count(), kUnknown);
  out.traversability.assign(grid.cell_count(), kUnknown);
  const int64_t dx = OriginIndex(map.grid.origin.x(), grid.resolution) - OriginIndex(grid.origin.x(), grid.resolution);
  const int64_t dy = OriginIndex(map.grid.origin.y(), grid.resolution) - OriginIndex(grid.origin.y(), grid.resolution);
  for (int row = 0; row < map.grid.height; ++row)
    for (int col = 0; col < map.grid.width; ++col) {
      const int64_t c = col + dx, r = row + dy;
      if (!grid.Contains(static_cast<int>(c), static_cast<int>(r))) continue;
      out.elevation[grid.Index(c, r)] = map.elevation[map.grid.Index(col, row)];
      out.traversability[grid.Index(c, r)] = map.traversability[map.grid.Index(col, row)];
    }
  return out;
}

ElevationMap BuildMergedElevationMap(const std::vector<Eigen::Vector3f>& points,
                                     const std::vector<PlaceCluster>& clusters,
                                     const TerrainOptions& options, ElevationBuildReport* report) {
  const Stopwatch watch;
  ElevationBuildReport local;
  const Eigen::AlignedBox2d everything(Eigen::Vector2d::Constant(-kHuge), Eigen::Vector2d::Constant(kHuge));
  const auto crops = FilteredCrops(points, clusters, everything, options, &local);
  Eigen::AlignedBox2d kept_bounds;
  for (const auto& crop : crops) kept_bounds.extend(XyBounds(crop));
  ElevationMap map;
  map.grid = AlignedGridCovering(kept_bounds, options.cell);
  map.elevation.assign(map.grid.cell_count(), kUnknown);
  const int64_t ox = OriginIndex(map.grid.origin.x(), options.cell);
  const int64_t oy = OriginIndex(map.grid.origin.y(), options.cell);
  const LatticeRange all{ox, oy, ox + map.grid.width - 1, oy + map.grid.height - 1};
  local.cells_written = MergeCrops(crops, all, options, map);
  ComputeTraversability(map, options);
  local.seconds = watch.Seconds();
  if (report) *report = local;
  return map;
}

void UpdateElevationRegion(ElevationMap& map, const std::vector<Eigen::Vector3f>& points,
                           const Eigen::AlignedBox3d& changed,
                           const std::vector<PlaceCluster>& clusters,
                           const TerrainOptions& options, ElevationBuildReport* report) {
  const Stopwatch watch;
  ElevationBuildReport local;
  if (changed.isEmpty()) {
    if (report) *report = local;
    return;
  }
  if (map.grid.cell_count() == 0) map.grid.resolution = options.cell;
  const double cell = map.grid.resolution;
  // Cells whose elevation may differ: the change grown by the filter's reach.
  const double reach = OverhangInfluenceRadius(options);
  const LatticeRange affected{LatticeIndex(changed.min().x() - reach, cell),
                              LatticeIndex(changed.min().y() - reach, cell),
                              LatticeIndex(changed.max().x() + reach, cell),
                              LatticeIndex(changed.max().y() + reach, cell)};
  // Points that can decide those cells: their extent grown by the reach again.
  const Eigen::AlignedBox2d crop_limit(
      Eigen::Vector2d(affected.x0 * cell - reach, affected.y0 * cell - reach),
      Eigen::Vector2d((affected.x1 + 1) * cell + reach, (affected.y1 + 1) * cell + reach));
  const auto crops = FilteredCrops(points, clusters, crop_limit, options, &local);
  Eigen::AlignedBox2d kept_in_affected;
  for (const auto& crop : crops)
    for (const Eigen::Vector3f& p : crop)
      if (affected.Contains(LatticeIndex(p.x(), cell), LatticeIndex(p.y(), cell)))
        kept_in_affected.extend(p.head<2>().cast<double>());
  const GridGeometry grown = GrownGrid(map.grid, kept_in_affected);
  if (!(grown == map.grid) || map.elevation.size() != static_cast<size_t>(map.grid.cell_count()))
    map = ResampleToGrid(map, grown);
  local.cells_written = MergeCrops(crops, affected, options, map);
  // Traversability changes within two strides of any changed elevation (one for h_max, one
  // for whether the neighbours are obstacles).
  const int64_t ox = OriginIndex(map.grid.origin.x(), cell), oy = OriginIndex(map.grid.origin.y(), cell);
  const int stride_cells = 2 * static_cast<int>(std::ceil(options.stride / cell));
  ComputeTraversabilityInWindow(map, options, static_cast<int>(std::max<int64_t>(affected.x0 - ox - stride_cells, 0)),
                                static_cast<int>(std::max<int64_t>(affected.y0 - oy - stride_cells, 0)),
                                static_cast<int>(std::min<int64_t>(affected.x1 - ox + 1 + stride_cells, map.grid.width)),
                                static_cast<int>(std::min<int64_t>(affected.y1 - oy + 1 + stride_cells, map.grid.height)));
  local.seconds = watch.Seconds();
  if (report) *report = local;
}

}  // namespace exomap::core::terrain
