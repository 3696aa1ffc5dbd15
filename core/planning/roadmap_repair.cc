// Roadmap::Repaired: carries the unchanged part of a roadmap over to a changed map and
// resamples only the changed regions.

#include <algorithm>
#include <cmath>
#include <random>

#include "core/common/stopwatch.h"
#include "core/planning/cell_sampler.h"
#include "core/planning/prm_builder.h"
#include "core/planning/roadmap.h"

namespace exomap::core::planning {
namespace {

std::vector<Region> Inflate(const std::vector<Region>& regions, double margin) {
  std::vector<Region> out;
  for (const Region& r : regions) {
    const Eigen::Vector2d lo = r.first.cwiseMin(r.second), hi = r.first.cwiseMax(r.second);
    out.push_back({lo.array() - margin, hi.array() + margin});
  }
  return out;
}

bool Touches(const std::vector<Region>& regions, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  return std::any_of(regions.begin(), regions.end(), [&](const Region& r) {
    return lo.x() <= r.second.x() && hi.x() >= r.first.x() && lo.y() <= r.second.y() &&
           hi.y() >= r.first.y();
  });
}

bool Touches(const std::vector<Region>& regions, const Eigen::Vector2d& p) {
  return Touches(regions, p, p);
}

}  // namespace

StatusOr<std::unique_ptr<Roadmap>> Roadmap::Repaired(
    NavigationGrid new_grid, const terrain::ElevationMap* elevation,
    const std::vector<Region>& changed_regions) const {
  const Stopwatch watch;
  if (!(new_grid.grid == grid_.grid) ||
      static_cast<int64_t>(new_grid.free.size()) != grid_.grid.cell_count()) {
    return InvalidArgument("a roadmap is repaired on a grid of the same geometry; rebuild it");
  }
  if (elevation != nullptr && !(elevation->grid == grid_.grid)) {
    return InvalidArgument("the elevation map's geometry differs from the navigation grid's");
  }
  std::unique_ptr<Roadmap> out(new Roadmap(std::move(new_grid), elevation, options_));
  const std::vector<Region> regions =
      Inflate(changed_regions, options_.CircumRadius() + grid_.grid.resolution);
  const FootprintChecker& checker = out->checker_;

  // Milestones: outside the regions kept as they are, inside kept when still valid.
  const size_t n = graph_.milestones.size();
  std::vector<int32_t> new_id(n, -1);
  std::vector<Milestone> milestones;
  int64_t old_in_regions = 0, kept_in_regions = 0;
  for (size_t i = 0; i < n; ++i) {
    const Milestone& m = graph_.milestones[i];
    const bool inside = Touches(regions, {m.x, m.y});
    old_in_regions += inside;
    if (inside && !checker.IsValid(m.x, m.y, m.yaw)) continue;
    kept_in_regions += inside;
    new_id[i] = static_cast<int32_t>(milestones.size());
    milestones.push_back(m);
  }
  // Edges: kept when both ends are kept and the motion misses the regions or is still valid.
  std::vector<std::pair<int32_t, int32_t>> edges;
  std::vector<uint8_t> reconnect(milestones.size(), 0);
  for (const auto& [u, v] : EdgeList(graph_)) {
    if (new_id[u] < 0 || new_id[v] < 0) {
      if (new_id[u] >= 0) reconnect[new_id[u]] = 1;
      if (new_id[v] >= 0) reconnect[new_id[v]] = 1;
      continue;
    }
    const Eigen::Vector2d a = graph_.Position(u), b = graph_.Position(v);
    if (Touches(regions, a.cwiseMin(b), a.cwiseMax(b)) && !checker.IsMotionValid(a, b)) {
      reconnect[new_id[u]] = reconnect[new_id[v]] = 1;
      continue;
    }
    edges.push_back({new_id[u], new_id[v]});
  }
  const int64_t kept_milestones = static_cast<int64_t>(milestones.size());
  const int64_t kept_edges = static_cast<int64_t>(edges.size());

  // Resample the regions at the density the old roadmap had there.
  const CellSampler old_cells(grid_, options_, &regions), new_cells(out->grid_, options_, &regions);
  const double density = old_cells.candidate_cells() > 0
                             ? static_cast<double>(old_in_regions) / old_cells.candidate_cells()
                             : static_cast<double>(n) / std::max<int64_t>(1, grid_.grid.cell_count());
  const int64_t wanted = std::max<int64_t>(
      new_cells.candidate_cells() > 0 ? 4 : 0,
      std::llround(density * new_cells.candidate_cells()) - kept_in_regions);
  std::mt19937 rng(options_.seed ^ static_cast<unsigned>(n));
  for (int64_t i = 0, tries = 0; i < wanted && tries < 50 * wanted; ++tries) {
    if (auto m = new_cells.Sample(rng, checker, 20)) {
      milestones.push_back(*m);
      reconnect.push_back(1);
      ++i;
    }
  }

  // Join new milestones, and old ones that lost edges, to their nearest valid neighbours.
  const Region area = GridArea(grid_.grid);
  const RoadmapGraph index = MakeRoadmapGraph(milestones, {}, area.first, area.second, kBucketSize);
  for (size_t i = 0; i < milestones.size(); ++i) {
    const Eigen::Vector2d p = index.Position(i);
    if (!reconnect[i] && !Touches(regions, p)) continue;
    for (int32_t j : index.Nearest(p, options_.roadmap_neighbors + 1, options_.query_radius)) {
      if (j != static_cast<int32_t>(i) && checker.IsMotionValid(p, index.Position(j))) {
        edges.push_back({static_cast<int32_t>(i), j});
      }
    }
  }
  auto lattice = lattice_ ? std::make_unique<GridAStar>(*lattice_, out->grid_, options_, changed_regions)
                          : nullptr;
  const int64_t bridges = out->FinishGraph(std::move(milestones), std::move(edges), std::move(lattice));
  out->stats_ = {static_cast<int64_t>(out->graph_.milestones.size()), out->graph_.edge_count(),
                 out->graph_.component_count,
                 watch.Seconds(),
                 kept_milestones, kept_edges, bridges};
  return out;
}

}  // namespace exomap::core::planning
