#pragma once
// Closes the roadmap's gaps: random sampling now and then leaves a narrow door without an
// edge through it, and a query must not answer "disconnected" where the body can walk.
// Roadmap components that one component of the lattice (GridAStar's moves) joins are
// linked by milestones along a lattice path, shortened with straight valid motions.

#include <cstdint>
#include <utility>
#include <vector>

#include "core/planning/footprint.h"
#include "core/planning/grid_astar.h"
#include "core/planning/roadmap_graph.h"

namespace exomap::core::planning {

struct BridgeStats {
  int64_t bridges = 0;           // lattice paths added
  int64_t milestones_added = 0;  // milestones along them
  int64_t unresolved = 0;        // components no valid bridge was found for
};

// Adds milestones and edges until the milestones standing in one lattice component share
// one roadmap component. `lattice` and `checker` must be built on the same grid.
BridgeStats BridgeComponents(const GridAStar& lattice, const FootprintChecker& checker,
                             std::vector<Milestone>& milestones,
                             std::vector<std::pair<int32_t, int32_t>>& edges);

}  // namespace exomap::core::planning
