#pragma once
// Milestone candidates drawn from the cells where the footprint may fit, a share of them
// from cells near obstacles (doors, corridors), the rest from open floor.

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "core/planning/footprint.h"
#include "core/planning/navigation_grid.h"
#include "core/planning/planner_options.h"
#include "core/planning/roadmap_graph.h"

namespace exomap::core::planning {

class CellSampler {
 public:
  // Candidate cells of `nav`; only those whose centres lie in `regions` when it is not null.
  CellSampler(const NavigationGrid& nav, const PlannerOptions& options,
              const std::vector<Region>* regions = nullptr);

  // A valid milestone (footprint valid at its random yaw), or nullopt after `attempts` draws.
  std::optional<Milestone> Sample(std::mt19937& rng, const FootprintChecker& checker,
                                  int attempts) const;

  // Cells samples may come from.
  int64_t candidate_cells() const { return static_cast<int64_t>(narrow_.size() + wide_.size()); }

 private:
  void AddCell(int col, int row);

  const NavigationGrid& nav_;
  double narrow_share_, circum_, in_, slack_;
  std::vector<int64_t> narrow_, wide_;
};

}  // namespace exomap::core::planning
