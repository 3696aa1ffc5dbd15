#include "core/planning/roadmap.h"

#include <cmath>

#include "core/common/stopwatch.h"
#include "core/planning/lattice_bridge.h"
#include "core/planning/prm_builder.h"

namespace exomap::core::planning {

const char* PlanStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk: return "ok";
    case PlanStatus::kStartNotTraversable: return "start not traversable";
    case PlanStatus::kGoalNotTraversable: return "goal not traversable";
    case PlanStatus::kDisconnected: return "disconnected";
    case PlanStatus::kDeadlineExceeded: return "deadline exceeded";
    case PlanStatus::kNoMap: return "no map";
  }
  return "unknown";
}

Roadmap::Roadmap(NavigationGrid grid, const terrain::ElevationMap* elevation,
                 const PlannerOptions& options)
    : options_(options),
      grid_(std::move(grid)),
      ground_z_(elevation != nullptr ? elevation->elevation : std::vector<float>{}),
      checker_(grid_, options_) {
  if (grid_.clearance.size() != grid_.free.size()) ComputeClearance(grid_);
}

namespace {

Status CheckInputs(const NavigationGrid& grid, const terrain::ElevationMap* elevation,
                   const PlannerOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return InvalidArgument("planner options: " + why);
  if (static_cast<int64_t>(grid.free.size()) != grid.grid.cell_count()) {
    return InvalidArgument("navigation grid: free mask size does not match the geometry");
  }
  if (elevation != nullptr && !(elevation->grid == grid.grid &&
                                static_cast<int64_t>(elevation->elevation.size()) ==
                                    grid.grid.cell_count())) {
    return InvalidArgument("the elevation map's geometry differs from the navigation grid's");
  }
  return Status::Ok();
}


}  // namespace

StatusOr<std::unique_ptr<Roadmap>> Roadmap::Build(NavigationGrid grid,
                                                  const terrain::ElevationMap* elevation,
                                                  const PlannerOptions& options) {
  const Stopwatch watch;
  EXOMAP_RETURN_IF_ERROR(CheckInputs(grid, elevation, options));
  std::unique_ptr<Roadmap> roadmap(new Roadmap(std::move(grid), elevation, options));
  StatusOr<RoadmapGraph> graph = BuildPrmGraph(roadmap->grid_, roadmap->checker_, options);
  if (!graph.ok()) return graph.status();
  std::vector<std::pair<int32_t, int32_t>> edges = EdgeList(*graph);  // before the move
  std::vector<Milestone> milestones = std::move(graph->milestones);
  const int64_t bridges = roadmap->FinishGraph(std::move(milestones), std::move(edges));
  roadmap->stats_ = {static_cast<int64_t>(roadmap->graph_.milestones.size()),
                     roadmap->graph_.edge_count(), roadmap->graph_.component_count,
                     watch.Seconds()};
  roadmap->stats_.bridges = bridges;
  return roadmap;
}

int64_t Roadmap::FinishGraph(std::vector<Milestone> milestones,
                             std::vector<std::pair<int32_t, int32_t>> edges,
                             std::unique_ptr<GridAStar> lattice) {
  if (!lattice) lattice = std::make_unique<GridAStar>(grid_, options_);
  const BridgeStats bridged = BridgeComponents(*lattice, checker_, milestones, edges);
  const Region area = GridArea(grid_.grid);
  graph_ = MakeRoadmapGraph(std::move(milestones), std::move(edges), area.first, area.second,
                            kBucketSize);
  lattice_ = std::move(lattice);
  occupant_.assign(grid_.grid.cell_count(), -1);
  for (size_t i = 0; i < graph_.milestones.size(); ++i) {
    const Eigen::Vector2i c = grid_.grid.CellOf(graph_.milestones[i].x, graph_.milestones[i].y);
    if (grid_.grid.Contains(c.x(), c.y())) occupant_[grid_.grid.Index(c.x(), c.y())] = static_cast<int32_t>(i);
  }
  return bridged.bridges;
}

bool Roadmap::IsValid(double x, double y, double yaw) const { return checker_.IsValid(x, y, yaw); }

double Roadmap::GroundZ(double x, double y) const {
  const Eigen::Vector2i c = grid_.grid.CellOf(x, y);
  if (ground_z_.empty()) return 0.0;
  // A walkable cell may be unobserved (a hole, floor only walked on): take the nearest
  // observed ground within half a metre, nearest ring first.
  const int max_ring = static_cast<int>(std::ceil(0.5 / grid_.grid.resolution));
  for (int ring = 0; ring <= max_ring; ++ring) {
    double sum = 0;
    int count = 0;
    for (int dr = -ring; dr <= ring; ++dr) {
      for (int dc = -ring; dc <= ring; ++dc) {
        if (std::max(std::abs(dc), std::abs(dr)) != ring) continue;
        if (!grid_.grid.Contains(c.x() + dc, c.y() + dr)) continue;
        const float z = ground_z_[grid_.grid.Index(c.x() + dc, c.y() + dr)];
        if (!std::isnan(z)) sum += z, ++count;
      }
    }
    if (count > 0) return sum / count;
  }
  return 0.0;
}

std::vector<Waypoint> Roadmap::ToWaypoints(const std::vector<Eigen::Vector2d>& points) const {
  std::vector<Waypoint> waypoints;
  waypoints.reserve(points.size());
  double yaw = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (i + 1 < points.size()) {
      const Eigen::Vector2d d = points[i + 1] - points[i];
      if (d.squaredNorm() > 0) yaw = std::atan2(d.y(), d.x());
    }
    waypoints.push_back({points[i].x(), points[i].y(), GroundZ(points[i].x(), points[i].y()), yaw});
  }
  return waypoints;
}

std::optional<Eigen::Vector2d> Roadmap::NearestValid(const Eigen::Vector2d& p,
                                                     double max_distance) const {
  if (checker_.IsValidAtSomeYaw(p.x(), p.y())) return p;
  const terrain::GridGeometry& g = grid_.grid;
  const Eigen::Vector2i c = g.CellOf(p.x(), p.y());
  const int max_ring = static_cast<int>(std::ceil(max_distance / g.resolution)) + 1;
  std::optional<Eigen::Vector2d> best;
  double best_distance = max_distance;
  for (int ring = 1; ring <= max_ring; ++ring) {
    if ((ring - 1) * g.resolution > best_distance) break;  // no nearer cell in later rings
    for (int dr = -ring; dr <= ring; ++dr) {
      for (int dc = -ring; dc <= ring; ++dc) {
        if (std::max(std::abs(dc), std::abs(dr)) != ring) continue;
        if (!grid_.IsFree(c.x() + dc, c.y() + dr)) continue;
        const Eigen::Vector2d q = g.CenterOf(c.x() + dc, c.y() + dr);
        const double d = (q - p).norm();
        if (d > best_distance || !checker_.IsValidAtSomeYaw(q.x(), q.y())) continue;
        best = q;
        best_distance = d;
      }
    }
  }
  return best;
}

}  // namespace exomap::core::planning
