#pragma once
// A probabilistic roadmap over the merged map (paper Sec. III-D), built with OMPL's PRM,
// kept per map version and repaired only where the map changed. Queries never grow it:
// they join start and goal to nearby milestones, compare connected components (an
// unreachable goal is answered at once), run A* on the graph and shorten the result.

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/status.h"
#include "core/planning/footprint.h"
#include "core/planning/grid_astar.h"
#include "core/planning/navigation_grid.h"
#include "core/planning/planner_options.h"
#include "core/planning/roadmap_graph.h"
#include "core/terrain/elevation_map.h"

namespace exomap::core::planning {

// A pose on a path: map-frame position, ground height, heading of travel.
struct Waypoint {
  double x = 0, y = 0, z = 0, yaw = 0;
};

enum class PlanStatus {
  kOk,
  kStartNotTraversable,
  kGoalNotTraversable,
  kDisconnected,      // no walkable route joins start and goal in this map version
  kDeadlineExceeded,
  kNoMap,  // the map version has no roadmap to plan on (the daemon says so; Plan never does)
};

// "ok", "start not traversable", "goal not traversable", "disconnected", "deadline exceeded",
// "no map".
const char* PlanStatusName(PlanStatus status);

struct PlannedPath {
  PlanStatus status = PlanStatus::kDisconnected;
  std::string message;              // a sentence for people when status is not kOk
  std::vector<Waypoint> waypoints;  // start to goal when kOk
  double length = 0;                // metres in x-y
  int64_t expanded = 0;             // graph nodes expanded (diagnostics)
};

struct RoadmapStats {
  int64_t milestones = 0, edges = 0, components = 0;
  double build_seconds = 0;  // Build, Repaired or Deserialize
  int64_t kept_milestones = 0, kept_edges = 0;  // Repaired only: carried over from the old roadmap
  int64_t bridges = 0;  // lattice paths added to join components sampling left apart
};

class Roadmap {  // immutable after Build/Repaired; Plan is const and thread-safe
 public:
  // Builds a roadmap on `grid` with OMPL's PRM. `elevation` (may be null: z = 0) gives the
  // z of waypoints and is copied; it must have the grid's geometry.
  static StatusOr<std::unique_ptr<Roadmap>> Build(NavigationGrid grid,
                                                  const terrain::ElevationMap* elevation,
                                                  const PlannerOptions& options);

  // A new roadmap for a changed map: keeps the milestones and edges outside the changed
  // regions that are still valid, drops the rest and resamples the regions.
  StatusOr<std::unique_ptr<Roadmap>> Repaired(NavigationGrid new_grid,
                                              const terrain::ElevationMap* elevation,
                                              const std::vector<Region>& changed_regions) const;

  // A path from start to goal, or a status saying why there is none, by `deadline`.
  PlannedPath Plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                   std::chrono::steady_clock::time_point deadline) const;

  // The valid state nearest to p within max_distance (for goals given as a place).
  std::optional<Eigen::Vector2d> NearestValid(const Eigen::Vector2d& p, double max_distance) const;

  // True when the footprint at (x, y, yaw) covers only free cells.
  bool IsValid(double x, double y, double yaw) const;

  // Milestones and edges as bytes (the grid is not included: it is rebuilt from the map).
  std::string Serialize() const;
  // The roadmap Serialize wrote, on `grid` (which must have the geometry it was built on).
  static StatusOr<std::unique_ptr<Roadmap>> Deserialize(std::string_view bytes,
                                                        NavigationGrid grid,
                                                        const terrain::ElevationMap* elevation,
                                                        const PlannerOptions& options);

  const NavigationGrid& grid() const { return grid_; }
  const RoadmapGraph& graph() const { return graph_; }
  const PlannerOptions& options() const { return options_; }
  RoadmapStats stats() const { return stats_; }

  Roadmap(const Roadmap&) = delete;
  Roadmap& operator=(const Roadmap&) = delete;

 private:
  Roadmap(NavigationGrid grid, const terrain::ElevationMap* elevation,
          const PlannerOptions& options);

  // Joins components the lattice connects (lattice_bridge.h), then sets graph_, lattice_
  // and occupant_; returns the number of bridges added. Builds the lattice when null.
  int64_t FinishGraph(std::vector<Milestone> milestones,
                      std::vector<std::pair<int32_t, int32_t>> edges,
                      std::unique_ptr<GridAStar> lattice = nullptr);
  // Ground height at (x, y): the cell's elevation, else the mean of the nearest observed
  // ring within 0.5 m, else 0.
  double GroundZ(double x, double y) const;
  std::vector<Waypoint> ToWaypoints(const std::vector<Eigen::Vector2d>& points) const;
  std::vector<Eigen::Vector2d> Shortcut(std::vector<Eigen::Vector2d> points) const;
  // Lattice path from p to the nearest cell a milestone stands on (`via`: the points between
  // p and the milestone), validated; nullopt when there is none within LatticeReachCells().
  struct LatticeLink {
    int32_t milestone;
    double length;
    std::vector<Eigen::Vector2d> via;
  };
  std::optional<LatticeLink> LinkAlongLattice(const Eigen::Vector2d& p) const;
  // A validated lattice path from start to goal within LatticeReachCells(), or nullopt.
  std::optional<std::vector<Eigen::Vector2d>> DirectAlongLattice(const Eigen::Vector2d& start,
                                                                 const Eigen::Vector2d& goal) const;
  // Cells a lattice fallback search may expand: a square of three query radii.
  int64_t LatticeReachCells() const;

  PlannerOptions options_;
  NavigationGrid grid_;
  std::vector<float> ground_z_;  // copy of the elevation layer (empty: z = 0)
  FootprintChecker checker_;
  RoadmapGraph graph_;
  RoadmapStats stats_;
  // The footprint lattice and, per cell, a milestone standing on it (-1 if none): the way
  // to the graph from a start or goal with no milestone in sight.
  std::unique_ptr<GridAStar> lattice_;
  std::vector<int32_t> occupant_;
};

}  // namespace exomap::core::planning
