#pragma once
// proto <-> core conversion of the navigation messages (elevation layers, regions),
// shared by the daemon and the client library.

#include <Eigen/Core>

#include "api/plan.h"
#include "core/common/status.h"
#include "core/merge/merge_stage.h"
#include "core/planning/roadmap.h"
#include "core/terrain/elevation_map.h"
#include "exomap/v1/navigation.pb.h"

namespace exomap::api {

// A rectangle of whole cells of a grid (core's; core::terrain::CellsOverlapping gives the
// window of a region).
using core::terrain::CellWindow;

// The whole grid as a window.
CellWindow WholeGrid(const core::terrain::GridGeometry& grid);

// Writes the window's cells of `map` (geometry and both layers) into `out`; the response's
// origin is the window's corner, so it is a self-contained grid.
void ToProto(const core::terrain::ElevationMap& map, const CellWindow& window,
             v1::GetElevationMapResponse* out);

// The elevation map a response carries; kInvalidArgument when its layer sizes do not match
// width * height or the geometry is unusable.
core::StatusOr<core::terrain::ElevationMap> FromProto(const v1::GetElevationMapResponse& in);

// Validates a region (finite, min < max) and returns its corners.
core::Status FromProto(const v1::Region& in, Eigen::Vector2d* min, Eigen::Vector2d* max);

// A region message of the box [min, max].
v1::Region ToRegionProto(const Eigen::Vector2d& min, const Eigen::Vector2d& max);

// A point message of `p`.
v1::Point2 ToPointProto(const Eigen::Vector2d& p);

// The path a PlanPath response carries, as sent (its status as FromProto below reads it).
PlanResult FromProto(const v1::PlanPathResponse& in);

// Plan statuses across the boundary; an unset or unknown value reads as kNoMap.
v1::PlanStatus ToProto(core::planning::PlanStatus status);
core::planning::PlanStatus FromProto(v1::PlanStatus status);

// Map event kinds across the boundary; an unset or unknown value reads as kCurrent (a new
// head: treat the whole map as changed).
v1::MapEventKind ToProto(core::merge::MapEventKind kind);
core::merge::MapEventKind FromProto(v1::MapEventKind kind);

}  // namespace exomap::api
