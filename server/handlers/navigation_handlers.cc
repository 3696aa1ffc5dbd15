#include "server/handlers/navigation_handlers.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "api/navigation_convert.h"
#include "core/planning/roadmap.h"
#include "server/client_text.h"
#include "server/map_view.h"
#include "server/place_labels.h"

namespace exomap::server {
namespace {

using Clock = std::chrono::steady_clock;
namespace planning = core::planning;

// How far from a place's centroid (then from each of its vertices) a goal may be moved to
// reach a traversable pose.
constexpr double kCentroidGoalRadius = 2.0;
constexpr double kVertexGoalRadius = 1.0;

grpc::Status Invalid(const std::string& message) {
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, message);
}

bool Finite(const v1::Point2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

grpc::Status ValidatePlanRequest(const v1::PlanPathRequest& request) {
  if (!request.has_start()) return Invalid("start is required");
  if (!Finite(request.start())) return Invalid("start must have finite x and y");
  switch (request.goal_case()) {
    case v1::PlanPathRequest::kGoalPoint:
      if (!Finite(request.goal_point())) return Invalid("goal_point must have finite x and y");
      return grpc::Status::OK;
    case v1::PlanPathRequest::kGoalLabel:
      if (request.goal_label().empty()) return Invalid("goal_label is empty");
      return grpc::Status::OK;
    default:
      return Invalid("a goal is required: goal_point or goal_label");
  }
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? "(none)" : out;
}

// The planning deadline: the call's deadline, but no later than plan_timeout_seconds from now.
Clock::time_point PlanDeadline(const ServiceContext& ctx, const grpc::ServerContext* rpc) {
  const auto budget = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(ctx.config.plan_timeout_seconds));
  Clock::time_point deadline = Clock::now() + budget;
  if (rpc) {
    const auto left = rpc->deadline() - std::chrono::system_clock::now();
    if (left < budget) deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(left);
  }
  return deadline;
}

bool CallExpired(const grpc::ServerContext* rpc) {
  return rpc && (rpc->IsCancelled() || rpc->deadline() <= std::chrono::system_clock::now());
}

// The traversable goal for a place label: the valid pose nearest the centroid of the
// labelled place nearest `start`, else nearest one of its vertices (nearest the centroid
// first). NOT_FOUND for an unknown label; nullopt goal when the place has no valid pose.
grpc::Status GoalForLabel(const MapSnapshot& snap, const std::string& label,
                          const Eigen::Vector2d& start, std::optional<Eigen::Vector2d>* goal) {
  const LabelledPlace* place = NearestPlaceWithLabel(snap.places, label, start);
  if (!place) {
    return grpc::Status(grpc::StatusCode::NOT_FOUND,
                        BoundedMessage("no place labelled '" + ClientText(label) +
                                       "' in map version " + std::to_string(snap.version) +
                                       "; known labels: " + Join(KnownLabels(snap.places))));
  }
  const Eigen::Vector2d centroid = place->centroid.head<2>();
  *goal = snap.roadmap->NearestValid(centroid, kCentroidGoalRadius);
  if (*goal) return grpc::Status::OK;
  std::vector<Eigen::Vector2d> vertices;
  for (const Eigen::Vector3d& v : place->vertex_positions) vertices.push_back(v.head<2>());
  std::sort(vertices.begin(), vertices.end(), [&](const auto& a, const auto& b) {
    return (a - centroid).squaredNorm() < (b - centroid).squaredNorm();
  });
  for (const Eigen::Vector2d& v : vertices) {
    *goal = snap.roadmap->NearestValid(v, kVertexGoalRadius);
    if (*goal) return grpc::Status::OK;
  }
  return grpc::Status::OK;
}

constexpr double kSnapRadius = 0.3;  // metres

void FillPath(const MapSnapshot& snap, const planning::PlannedPath& path,
              v1::PlanPathResponse* response) {
  response->set_status(api::ToProto(path.status));
  response->set_message(path.message);
  response->set_length(path.length);
  std::vector<Eigen::Vector2d> xy;
  for (const planning::Waypoint& w : path.waypoints) {
    v1::Waypoint* out = response->add_waypoints();
    out->set_x(w.x);
    out->set_y(w.y);
    out->set_z(w.z);
    out->set_yaw(w.yaw);
    xy.emplace_back(w.x, w.y);
  }
  for (const std::string& label : PlacesAlongPath(snap.places, xy)) response->add_places(label);
}

}  // namespace

grpc::Status HandlePlanPath(ServiceContext& ctx, grpc::ServerContext* rpc,
                            const v1::PlanPathRequest& request, v1::PlanPathResponse* response) {
  if (grpc::Status s = ValidatePlanRequest(request); !s.ok()) return s;
  const std::shared_ptr<const MapSnapshot> snap = ctx.map_view->Current();
  if (snap->version == 0) {
    return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                        "the map is empty: no session has been merged yet");
  }
  response->set_version(snap->version);
  if (!snap->roadmap) {
    response->set_status(api::ToProto(planning::PlanStatus::kNoMap));
    response->set_message("map version " + std::to_string(snap->version) +
                          " has no roadmap (no traversable terrain was built)");
    return grpc::Status::OK;
  }
  const Eigen::Vector2d start(request.start().x(), request.start().y());
  std::optional<Eigen::Vector2d> goal;
  if (request.goal_case() == v1::PlanPathRequest::kGoalPoint) {
    goal = Eigen::Vector2d(request.goal_point().x(), request.goal_point().y());
  } else if (grpc::Status s = GoalForLabel(*snap, request.goal_label(), start, &goal); !s.ok()) {
    return s;
  }
  if (!goal) {
    response->set_status(v1::PLAN_STATUS_GOAL_NOT_TRAVERSABLE);
    response->set_message("no traversable pose near place '" + ClientText(request.goal_label()) +
                          "'");
    return grpc::Status::OK;
  }
  // A point a little off walkable ground (a goal picked on a wall's edge, a start read
  // from a noisy localisation) is moved to the nearest pose the body fits, within
  // kSnapRadius; farther away Plan answers *_NOT_TRAVERSABLE.
  const Eigen::Vector2d snapped_start = snap->roadmap->NearestValid(start, kSnapRadius).value_or(start);
  goal = snap->roadmap->NearestValid(*goal, kSnapRadius).value_or(*goal);
  response->mutable_goal()->set_x(goal->x());
  response->mutable_goal()->set_y(goal->y());
  const planning::PlannedPath path =
      snap->roadmap->Plan(snapped_start, *goal, PlanDeadline(ctx, rpc));
  if (path.status == planning::PlanStatus::kDeadlineExceeded && CallExpired(rpc)) {
    return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                        "the call's deadline passed before a path was found");
  }
  FillPath(*snap, path, response);
  return grpc::Status::OK;
}

}  // namespace exomap::server
