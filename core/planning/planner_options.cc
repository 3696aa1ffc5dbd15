#include "core/planning/planner_options.h"

#include <algorithm>
#include <cmath>

namespace exomap::core::planning {

bool PlannerOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (!(footprint_x > 0) || !(footprint_y > 0)) return fail("footprint sides must be positive");
  if (!(body_height > floor_clearance)) return fail("body_height must exceed floor_clearance");
  if (!(floor_clearance >= 0)) return fail("floor_clearance must not be negative");
  if (max_milestones < 2) return fail("max_milestones must be at least 2");
  if (!(roadmap_seconds > 0)) return fail("roadmap_seconds must be positive");
  if (roadmap_neighbors < 1 || query_neighbors < 1) return fail("neighbour counts must be >= 1");
  if (!(query_radius > 0)) return fail("query_radius must be positive");
  if (!(narrow_sample_share >= 0 && narrow_sample_share <= 1)) {
    return fail("narrow_sample_share must lie in [0, 1]");
  }
  return true;
}

double PlannerOptions::CircumRadius() const { return 0.5 * std::hypot(footprint_x, footprint_y); }

double PlannerOptions::InRadius() const { return 0.5 * std::min(footprint_x, footprint_y); }

}  // namespace exomap::core::planning
