#include "core/planning/navigation_grid.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace exomap::core::planning {
namespace {

// An inclusive range of cells.
struct CellBox {
  int col0, row0, col1, row1;
  bool Empty() const { return col0 > col1 || row0 > row1; }
};

CellBox WholeGrid(const terrain::GridGeometry& g) { return {0, 0, g.width - 1, g.height - 1}; }

// The cells whose centres lie in the region, clipped to the grid.
CellBox CellsOf(const terrain::GridGeometry& g, const Region& region) {
  const double r = g.resolution;
  CellBox box;
  box.col0 = std::max(0, static_cast<int>(std::ceil((region.first.x() - g.origin.x()) / r - 0.5)));
  box.row0 = std::max(0, static_cast<int>(std::ceil((region.first.y() - g.origin.y()) / r - 0.5)));
  box.col1 = std::min(g.width - 1,
                      static_cast<int>(std::floor((region.second.x() - g.origin.x()) / r - 0.5)));
  box.row1 = std::min(g.height - 1,
                      static_cast<int>(std::floor((region.second.y() - g.origin.y()) / r - 0.5)));
  return box;
}

// Sets free[] inside the box from terrain alone: known and traversable enough.
void ApplyTerrain(NavigationGrid& nav, const terrain::ElevationMap& elevation,
                  const PlannerOptions& options, const CellBox& box) {
  for (int row = box.row0; row <= box.row1; ++row) {
    for (int col = box.col0; col <= box.col1; ++col) {
      const int64_t i = nav.grid.Index(col, row);
      const float t = elevation.traversability[i];
      nav.free[i] = elevation.IsKnown(i) && !std::isnan(t) && t > options.min_traversability;
    }
  }
}

// Clears free[] for the box's cells whose body column holds an occupied voxel.
void ApplyBodyColumn(NavigationGrid& nav, const terrain::ElevationMap& elevation,
                     const octomap::OcTree& tree, const PlannerOptions& options,
                     const CellBox& box) {
  const terrain::GridGeometry& g = nav.grid;
  double tmin[3], tmax[3];
  tree.getMetricMin(tmin[0], tmin[1], tmin[2]);
  tree.getMetricMax(tmax[0], tmax[1], tmax[2]);
  if (tree.size() == 0) return;
  const double r = g.resolution;
  const double x0 = std::max(tmin[0], g.origin.x() + box.col0 * r);
  const double y0 = std::max(tmin[1], g.origin.y() + box.row0 * r);
  const double x1 = std::min(tmax[0], g.origin.x() + (box.col1 + 1) * r);
  const double y1 = std::min(tmax[1], g.origin.y() + (box.row1 + 1) * r);
  if (x0 >= x1 || y0 >= y1) return;
  const octomap::point3d bmin(x0, y0, tmin[2]), bmax(x1, y1, tmax[2]);
  for (auto it = tree.begin_leafs_bbx(bmin, bmax), end = tree.end_leafs_bbx(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double half = 0.5 * it.getSize();
    const double cx = it.getX(), cy = it.getY(), cz = it.getZ();
    const CellBox cells = CellsOf(g, {{cx - half, cy - half}, {cx + half - 1e-9, cy + half - 1e-9}});
    const int c0 = std::max(cells.col0, box.col0), c1 = std::min(cells.col1, box.col1);
    const int r0 = std::max(cells.row0, box.row0), r1 = std::min(cells.row1, box.row1);
    for (int row = r0; row <= r1; ++row) {
      for (int col = c0; col <= c1; ++col) {
        const int64_t i = g.Index(col, row);
        if (!nav.free[i]) continue;
        const double ground = elevation.elevation[i];
        const bool overlaps = cz + half > ground + options.floor_clearance &&
                              cz - half < ground + options.body_height;
        if (overlaps) nav.free[i] = 0;
      }
    }
  }
}

// Marks free exactly the unobserved cells of the box that lie in small holes of walkable ground:
// at least 5 of their 8 neighbours are observed and free. Depth cameras leave such holes
// in floors (grazing rays, dropouts); a hole wider than two cells stays unknown. Only
// observed cells count as neighbours, so the result does not depend on the order cells
// are visited or on earlier fills (a region update equals a rebuild).
void FillSmallHoles(NavigationGrid& nav, const terrain::ElevationMap& elevation,
                    const CellBox& box) {
  const terrain::GridGeometry& g = nav.grid;
  auto observed_free = [&](int col, int row) {
    if (!g.Contains(col, row)) return false;
    const int64_t j = g.Index(col, row);
    return elevation.IsKnown(j) && nav.free[j] != 0;
  };
  std::vector<std::pair<int64_t, uint8_t>> decided;
  for (int row = box.row0; row <= box.row1; ++row) {
    for (int col = box.col0; col <= box.col1; ++col) {
      if (elevation.IsKnown(g.Index(col, row))) continue;
      int free_neighbours = 0;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc)
          if ((dr != 0 || dc != 0) && observed_free(col + dc, row + dr)) ++free_neighbours;
      decided.emplace_back(g.Index(col, row), free_neighbours >= 5 ? 1 : 0);
    }
  }
  for (const auto& [i, free] : decided) nav.free[i] = free;
}

// The box grown by one cell on every side (neighbours of its edge cells may be holes).
CellBox Grown(const CellBox& box, const terrain::GridGeometry& g) {
  return {std::max(box.col0 - 1, 0), std::max(box.row0 - 1, 0), std::min(box.col1 + 1, g.width - 1),
          std::min(box.row1 + 1, g.height - 1)};
}

}  // namespace

float NavigationGrid::ClearanceAt(double x, double y) const {
  const Eigen::Vector2i c = grid.CellOf(x, y);
  if (!grid.Contains(c.x(), c.y()) || clearance.empty()) return 0.0f;
  return clearance[grid.Index(c.x(), c.y())];
}

void ComputeClearance(NavigationGrid& nav) {
  const terrain::GridGeometry& g = nav.grid;
  // One-cell border of non-free cells: outside the grid is not walkable.
  cv::Mat mask(g.height + 2, g.width + 2, CV_8UC1, cv::Scalar(0));
  for (int row = 0; row < g.height; ++row) {
    uint8_t* out = mask.ptr<uint8_t>(row + 1) + 1;
    const uint8_t* in = nav.free.data() + g.Index(0, row);
    for (int col = 0; col < g.width; ++col) out[col] = in[col] ? 255 : 0;
  }
  cv::Mat distance;
  cv::distanceTransform(mask, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  nav.clearance.assign(g.cell_count(), 0.0f);
  const float scale = static_cast<float>(g.resolution);
  for (int row = 0; row < g.height; ++row) {
    const float* in = distance.ptr<float>(row + 1) + 1;
    float* out = nav.clearance.data() + g.Index(0, row);
    for (int col = 0; col < g.width; ++col) out[col] = in[col] * scale;
  }
}

NavigationGrid MakeNavigationGrid(const terrain::GridGeometry& grid, std::vector<uint8_t> free) {
  NavigationGrid nav;
  nav.grid = grid;
  nav.free = std::move(free);
  nav.free.resize(grid.cell_count(), 0);
  ComputeClearance(nav);
  return nav;
}

NavigationGrid BuildNavigationGrid(const terrain::ElevationMap& elevation,
                                   const octomap::OcTree* lifelong, const PlannerOptions& options) {
  NavigationGrid nav;
  nav.grid = elevation.grid;
  nav.free.assign(nav.grid.cell_count(), 0);
  const CellBox all = WholeGrid(nav.grid);
  if (all.Empty()) return nav;
  ApplyTerrain(nav, elevation, options, all);
  if (lifelong != nullptr) ApplyBodyColumn(nav, elevation, *lifelong, options, all);
  FillSmallHoles(nav, elevation, all);
  ComputeClearance(nav);
  return nav;
}

void UpdateNavigationGrid(NavigationGrid& nav, const terrain::ElevationMap& elevation,
                          const octomap::OcTree* lifelong, const std::vector<Region>& regions,
                          const PlannerOptions& options) {
  for (const Region& region : regions) {
    const CellBox box = CellsOf(nav.grid, region);
    if (box.Empty()) continue;
    ApplyTerrain(nav, elevation, options, box);
    if (lifelong != nullptr) ApplyBodyColumn(nav, elevation, *lifelong, options, box);
  }
  for (const Region& region : regions) {
    const CellBox box = CellsOf(nav.grid, region);
    if (!box.Empty()) FillSmallHoles(nav, elevation, Grown(box, nav.grid));
  }
  ComputeClearance(nav);
}

}  // namespace exomap::core::planning

namespace exomap::core::planning {
namespace {

// Marks the unobserved cells within `radius` of segment ab.
void MarkSegment(NavigationGrid& nav, const terrain::ElevationMap& elevation,
                 const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius) {
  const terrain::GridGeometry& g = nav.grid;
  const Eigen::Vector2d lo = a.cwiseMin(b).array() - radius, hi = a.cwiseMax(b).array() + radius;
  const CellBox box = CellsOf(g, {lo, hi});
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  for (int row = box.row0; row <= box.row1; ++row) {
    for (int col = box.col0; col <= box.col1; ++col) {
      const int64_t i = g.Index(col, row);
      if (elevation.IsKnown(i)) continue;
      const Eigen::Vector2d p = g.CenterOf(col, row);
      const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
      if ((a + t * ab - p).norm() <= radius) nav.free[i] = 1;
    }
  }
}

}  // namespace

void MarkWalkedCells(NavigationGrid& nav, const terrain::ElevationMap& elevation,
                     const std::vector<std::vector<Eigen::Vector2d>>& walked, double radius) {
  for (const std::vector<Eigen::Vector2d>& line : walked) {
    for (size_t k = 0; k < line.size(); ++k) {
      MarkSegment(nav, elevation, line[k], line[k + 1 < line.size() ? k + 1 : k], radius);
    }
  }
  ComputeClearance(nav);
}

}  // namespace exomap::core::planning
