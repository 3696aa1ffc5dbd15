#include "api/navigation_convert.h"

#include <cmath>
#include <string>

namespace exomap::api {

using core::terrain::ElevationMap;
using core::terrain::GridGeometry;

CellWindow WholeGrid(const GridGeometry& grid) { return CellWindow{0, 0, grid.width, grid.height}; }

void ToProto(const ElevationMap& map, const CellWindow& window, v1::GetElevationMapResponse* out) {
  const Eigen::Vector2d corner =
      map.grid.origin + map.grid.resolution * Eigen::Vector2d(window.col, window.row);
  out->set_origin_x(corner.x());
  out->set_origin_y(corner.y());
  out->set_resolution(map.grid.resolution);
  out->set_width(window.cols);
  out->set_height(window.rows);
  out->mutable_elevation()->Reserve(static_cast<int>(window.cell_count()));
  out->mutable_traversability()->Reserve(static_cast<int>(window.cell_count()));
  for (int r = 0; r < window.rows; ++r) {
    const int64_t first = map.grid.Index(window.col, window.row + r);
    for (int c = 0; c < window.cols; ++c) {
      out->add_elevation(map.elevation[first + c]);
      out->add_traversability(map.traversability[first + c]);
    }
  }
}

core::StatusOr<ElevationMap> FromProto(const v1::GetElevationMapResponse& in) {
  if (in.width() < 0 || in.height() < 0 || !(in.resolution() > 0) ||
      !std::isfinite(in.origin_x()) || !std::isfinite(in.origin_y())) {
    return core::InvalidArgument("elevation map has an unusable geometry (width " +
                                 std::to_string(in.width()) + ", height " +
                                 std::to_string(in.height()) + ", resolution " +
                                 std::to_string(in.resolution()) + ")");
  }
  ElevationMap map;
  map.grid.origin = {in.origin_x(), in.origin_y()};
  map.grid.resolution = in.resolution();
  map.grid.width = in.width();
  map.grid.height = in.height();
  const int64_t cells = map.grid.cell_count();
  if (in.elevation_size() != cells || in.traversability_size() != cells) {
    return core::InvalidArgument("elevation map of " + std::to_string(cells) + " cells carries " +
                                 std::to_string(in.elevation_size()) + " elevations and " +
                                 std::to_string(in.traversability_size()) + " traversabilities");
  }
  map.elevation.assign(in.elevation().begin(), in.elevation().end());
  map.traversability.assign(in.traversability().begin(), in.traversability().end());
  return map;
}

core::Status FromProto(const v1::Region& in, Eigen::Vector2d* min, Eigen::Vector2d* max) {
  *min = {in.min_x(), in.min_y()};
  *max = {in.max_x(), in.max_y()};
  if (!min->allFinite() || !max->allFinite()) {
    return core::InvalidArgument("region corners must be finite numbers");
  }
  if (!(min->x() < max->x()) || !(min->y() < max->y())) {
    return core::InvalidArgument("region must have min_x < max_x and min_y < max_y");
  }
  return core::Status::Ok();
}

v1::Region ToRegionProto(const Eigen::Vector2d& min, const Eigen::Vector2d& max) {
  v1::Region r;
  r.set_min_x(min.x());
  r.set_min_y(min.y());
  r.set_max_x(max.x());
  r.set_max_y(max.y());
  return r;
}

v1::MapEventKind ToProto(core::merge::MapEventKind kind) {
  using core::merge::MapEventKind;
  switch (kind) {
    case MapEventKind::kCurrent: return v1::MAP_EVENT_KIND_CURRENT;
    case MapEventKind::kLoaded: return v1::MAP_EVENT_KIND_LOADED;
    case MapEventKind::kMerged: return v1::MAP_EVENT_KIND_MERGED;
    case MapEventKind::kRolledBack: return v1::MAP_EVENT_KIND_ROLLED_BACK;
  }
  return v1::MAP_EVENT_KIND_UNSPECIFIED;
}

core::merge::MapEventKind FromProto(v1::MapEventKind kind) {
  using core::merge::MapEventKind;
  switch (kind) {
    case v1::MAP_EVENT_KIND_LOADED: return MapEventKind::kLoaded;
    case v1::MAP_EVENT_KIND_MERGED: return MapEventKind::kMerged;
    case v1::MAP_EVENT_KIND_ROLLED_BACK: return MapEventKind::kRolledBack;
    default: return MapEventKind::kCurrent;
  }
}

v1::PlanStatus ToProto(core::planning::PlanStatus status) {
  using core::planning::PlanStatus;
  switch (status) {
    case PlanStatus::kOk: return v1::PLAN_STATUS_OK;
    case PlanStatus::kStartNotTraversable: return v1::PLAN_STATUS_START_NOT_TRAVERSABLE;
    case PlanStatus::kGoalNotTraversable: return v1::PLAN_STATUS_GOAL_NOT_TRAVERSABLE;
    case PlanStatus::kDisconnected: return v1::PLAN_STATUS_DISCONNECTED;
    case PlanStatus::kDeadlineExceeded: return v1::PLAN_STATUS_DEADLINE_EXCEEDED;
    case PlanStatus::kNoMap: return v1::PLAN_STATUS_NO_MAP;
  }
  return v1::PLAN_STATUS_UNSPECIFIED;
}

core::planning::PlanStatus FromProto(v1::PlanStatus status) {
  using core::planning::PlanStatus;
  switch (status) {
    case v1::PLAN_STATUS_OK: return PlanStatus::kOk;
    case v1::PLAN_STATUS_START_NOT_TRAVERSABLE: return PlanStatus::kStartNotTraversable;
    case v1::PLAN_STATUS_GOAL_NOT_TRAVERSABLE: return PlanStatus::kGoalNotTraversable;
    case v1::PLAN_STATUS_DISCONNECTED: return PlanStatus::kDisconnected;
    case v1::PLAN_STATUS_DEADLINE_EXCEEDED: return PlanStatus::kDeadlineExceeded;
    default: return PlanStatus::kNoMap;
  }
}

v1::Point2 ToPointProto(const Eigen::Vector2d& p) {
  v1::Point2 out;
  out.set_x(p.x());
  out.set_y(p.y());
  return out;
}

PlanResult FromProto(const v1::PlanPathResponse& r) {
  PlanResult plan;
  plan.status = FromProto(r.status());
  plan.message = r.message();
  plan.length = r.length();
  plan.version = r.version();
  plan.goal = {r.goal().x(), r.goal().y()};
  for (const v1::Waypoint& w : r.waypoints()) plan.waypoints.push_back({w.x(), w.y(), w.z(), w.yaw()});
  plan.places.assign(r.places().begin(), r.places().end());
  return plan;
}

}  // namespace exomap::api
