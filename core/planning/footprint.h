#pragma once
// The footprint test on a NavigationGrid: a pose is valid when every cell whose centre lies
// inside the footprint rectangle (rotated by yaw) is free. Motions are straight segments
// walked at the heading of travel, checked every grid cell.

#include <Eigen/Core>

#include "core/planning/navigation_grid.h"
#include "core/planning/planner_options.h"

namespace exomap::core::planning {

class FootprintChecker {
 public:
  // Keeps a reference to `nav`, which must outlive the checker.
  FootprintChecker(const NavigationGrid& nav, const PlannerOptions& options);

  // True when the footprint centred on (x, y) at yaw covers only free cells.
  bool IsValid(double x, double y, double yaw) const;
  // True when the body can walk straight from a to b facing the direction of travel
  // (poses checked every cell; a zero-length motion needs the body to fit at some yaw).
  bool IsMotionValid(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  // True when the footprint is valid at one of 18 yaws spread over its symmetry.
  bool IsValidAtSomeYaw(double x, double y) const;

 private:
  bool ExactCheck(double x, double y, double yaw) const;

  const NavigationGrid& nav_;
  double half_x_, half_y_, circum_, in_;
  double cell_slack_;  // half a cell's diagonal: (x, y) to its cell centre at most
};

}  // namespace exomap::core::planning
