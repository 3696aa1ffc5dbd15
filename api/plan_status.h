#pragma once
// The wire names of the plan statuses, without generated headers: what applications print.

#include "core/planning/roadmap.h"

namespace exomap::api {

// "OK", "START_NOT_TRAVERSABLE", ...: the names of exomap.v1.PlanStatus without the
// PLAN_STATUS_ prefix, as the CLI and its --json print them.
const char* PlanStatusProtoName(core::planning::PlanStatus status);

}  // namespace exomap::api
