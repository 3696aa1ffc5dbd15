#pragma once
// What PlanPath answers, as applications hold it (no generated headers): the path and the
// wire names of the plan statuses.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/planning/roadmap.h"

namespace exomap::api {

// One pose along a path, map frame.
struct Waypoint {
  double x = 0, y = 0, z = 0, yaw = 0;
};

// A planned path, or why there is none (exomap.v1.PlanPathResponse).
struct PlanResult {
  core::planning::PlanStatus status = core::planning::PlanStatus::kOk;
  std::string message;
  std::vector<Waypoint> waypoints;
  double length = 0;                // metres in x-y
  int64_t version = 0;              // the map version planned on
  std::vector<std::string> places;  // labels passed, in order
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();  // the goal planned to
  bool ok() const { return status == core::planning::PlanStatus::kOk; }
};

// "OK", "START_NOT_TRAVERSABLE", ...: the names of exomap.v1.PlanStatus without the
// PLAN_STATUS_ prefix, as the CLI and its --json print them.
const char* PlanStatusProtoName(core::planning::PlanStatus status);

}  // namespace exomap::api
