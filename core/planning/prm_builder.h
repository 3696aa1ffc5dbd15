#pragma once
// Roadmap construction with OMPL 1.5's PRM on an SE2 space bounded by the grid, with the
// footprint checker as state validity, motion validity and (through CellSampler) sampler.

#include <memory>

#include "core/common/status.h"
#include "core/planning/cell_sampler.h"
#include "core/planning/footprint.h"
#include "core/planning/navigation_grid.h"
#include "core/planning/planner_options.h"
#include "core/planning/roadmap_graph.h"

namespace ompl::base {
class SpaceInformation;
}

namespace exomap::core::planning {

// Bucket size of the roadmap's nearest-milestone index, metres.
inline constexpr double kBucketSize = 1.0;

// Grows a PRM until options.max_milestones or options.roadmap_seconds and returns it as a
// compact graph. Errors: kInvalidArgument for an empty grid or no cell the body fits on.
StatusOr<RoadmapGraph> BuildPrmGraph(const NavigationGrid& nav, const FootprintChecker& checker,
                                     const PlannerOptions& options);

// An SE2 space bounded by the grid with the footprint as state and motion validity and
// `cells` as valid-state sampler; set up. The arguments must outlive it. May throw
// ompl::Exception.
std::shared_ptr<ompl::base::SpaceInformation> MakeFootprintSpace(const NavigationGrid& nav,
                                                                 const FootprintChecker& checker,
                                                                 const CellSampler& cells,
                                                                 unsigned seed);

// The grid's x-y extent (min, max corner).
Region GridArea(const terrain::GridGeometry& grid);

}  // namespace exomap::core::planning
