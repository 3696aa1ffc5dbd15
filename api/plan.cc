#include "api/plan.h"

namespace exomap::api {

const char* PlanStatusProtoName(core::planning::PlanStatus status) {
  using core::planning::PlanStatus;
  switch (status) {
    case PlanStatus::kOk: return "OK";
    case PlanStatus::kStartNotTraversable: return "START_NOT_TRAVERSABLE";
    case PlanStatus::kGoalNotTraversable: return "GOAL_NOT_TRAVERSABLE";
    case PlanStatus::kDisconnected: return "DISCONNECTED";
    case PlanStatus::kDeadlineExceeded: return "DEADLINE_EXCEEDED";
    case PlanStatus::kNoMap: return "NO_MAP";
  }
  return "UNKNOWN";
}

}  // namespace exomap::api
