#pragma once
// The baseline and test oracle: 8-connected A* over the footprint-inflated grid. A straight
// move needs the axis-aligned footprint valid at both cells, a diagonal one the footprint
// turned by 45 degrees (the rectangle faces the direction of travel, like the roadmap).

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/planning/footprint.h"
#include "core/planning/navigation_grid.h"

namespace exomap::core::planning {

struct GridAStarResult {
  bool found = false;
  double length = 0;                    // metres, cell centre to cell centre
  std::vector<Eigen::Vector2d> path;    // cell centres, start to goal
  int64_t expanded = 0;
};

class GridAStar {
 public:
  // Precomputes the two inflated masks (axis-aligned, 45 degrees) of `nav`.
  GridAStar(const NavigationGrid& nav, const PlannerOptions& options);
  // The masks of `previous` with the cells near `changed` (within the footprint's reach)
  // recomputed on `nav`, which must have previous's geometry.
  GridAStar(const GridAStar& previous, const NavigationGrid& nav, const PlannerOptions& options,
            const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& changed);

  // Shortest 8-connected path between the cells holding start and goal; found = false when
  // either cell is blocked, they are not connected, or the deadline passes.
  GridAStarResult Plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                       std::chrono::steady_clock::time_point deadline =
                           std::chrono::steady_clock::time_point::max()) const;

  // Whether the body may stand on the cell holding p (some move out of it is allowed).
  bool IsStandable(const Eigen::Vector2d& p) const;

  // Dijkstra from the cell holding start to the nearest cell where is_goal(cell index) holds,
  // giving up after max_expanded cells and staying within radius_cells (rows and columns)
  // of the start when radius_cells > 0; found = false when none was reached.
  GridAStarResult SearchUntil(const Eigen::Vector2d& start,
                              const std::function<bool(int64_t)>& is_goal,
                              int64_t max_expanded, int radius_cells = 0) const;

  const terrain::GridGeometry& grid() const { return grid_; }

  // Connected-component id per cell under the moves Plan takes; -1 where not standable.
  std::vector<int32_t> Components() const;

 private:
  // Recomputes both masks for the cells [col0, col1] x [row0, row1] (clipped).
  void ComputeMasks(const NavigationGrid& nav, const PlannerOptions& options, int col0, int row0,
                    int col1, int row1);
  // Best-first search from `source`; priority = g + heuristic(cell); stops at the first
  // closed cell where is_goal holds.
  template <typename Heuristic, typename IsGoal>
  GridAStarResult Search(int64_t source, const Heuristic& heuristic, const IsGoal& is_goal,
                         int64_t max_expanded, std::chrono::steady_clock::time_point deadline,
                         int radius_cells) const;

  terrain::GridGeometry grid_;
  std::vector<uint8_t> axis_ok_, diagonal_ok_;
};

}  // namespace exomap::core::planning
