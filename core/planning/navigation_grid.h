#pragma once
// Which cells the body's centre may stand on: walkable ground (known, traversable) with the
// body column clear in the lifelong octree. The footprint is applied later (footprint.h).

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/planning/planner_options.h"
#include "core/terrain/elevation_map.h"

namespace octomap {
class OcTree;
}

namespace exomap::core::planning {

// An axis-aligned map-frame box (min corner, max corner) in x-y.
using Region = std::pair<Eigen::Vector2d, Eigen::Vector2d>;

struct NavigationGrid {
  terrain::GridGeometry grid;
  std::vector<uint8_t> free;  // 1: walkable and body column clear; 0 otherwise
  // Metres from each cell's centre to the nearest non-free cell's centre (cells outside
  // the grid count as non-free); filled by ComputeClearance.
  std::vector<float> clearance;

  bool IsFree(int col, int row) const { return grid.Contains(col, row) && free[grid.Index(col, row)]; }
  // Clearance of the cell holding (x, y); 0 outside the grid.
  float ClearanceAt(double x, double y) const;
};

// A grid from a ready free mask (e.g. an occupancy image); computes the clearance.
NavigationGrid MakeNavigationGrid(const terrain::GridGeometry& grid, std::vector<uint8_t> free);

// Recomputes nav.clearance from nav.free.
void ComputeClearance(NavigationGrid& nav);

// Per-cell validity for the body's centre from terrain + octree. `lifelong` may be null:
// then no body-column check is made.
NavigationGrid BuildNavigationGrid(const terrain::ElevationMap& elevation,
                                   const octomap::OcTree* lifelong, const PlannerOptions& options);

// Recomputes the cells inside the regions only (after a merge), then the clearance.
// The elevation map must have nav's geometry.
void UpdateNavigationGrid(NavigationGrid& nav, const terrain::ElevationMap& elevation,
                          const octomap::OcTree* lifelong, const std::vector<Region>& regions,
                          const PlannerOptions& options);

// Marks free the unobserved cells within `radius` of the walked polylines (the merged
// sessions' trajectories, map frame): the exoskeleton stood there, though no camera saw
// that floor (it looks ahead, not down, so the floor under and just ahead of the start of a
// walk is never observed). Observed cells keep what the terrain says, so an obstacle seen
// later on a walked path still blocks it. Recomputes the clearance.
void MarkWalkedCells(NavigationGrid& nav, const terrain::ElevationMap& elevation,
                     const std::vector<std::vector<Eigen::Vector2d>>& walked, double radius);

}  // namespace exomap::core::planning
