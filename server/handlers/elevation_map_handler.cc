#include <cmath>
#include <cstdio>
#include <string>

#include "api/navigation_convert.h"
#include "server/grpc_status.h"
#include "server/handlers/navigation_handlers.h"
#include "server/map_view.h"
#include "server/snapshot_loader.h"

namespace exomap::server {
namespace {

// Bytes a response needs per cell (two packed floats) and for everything else.
constexpr int64_t kBytesPerCell = 2 * sizeof(float);
constexpr int64_t kResponseOverhead = 4096;

std::string Metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// The snapshot of `version` (0: head): the current one, or one loaded from the store.
grpc::Status SnapshotOf(ServiceContext& ctx, int64_t version,
                        std::shared_ptr<const MapSnapshot>* out) {
  *out = ctx.map_view->Current();
  if (version == 0 || version == (*out)->version) return grpc::Status::OK;
  if (version < 0) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "version must be >= 0 (0: head)");
  }
  core::StatusOr<core::MapState> state = ctx.maps->LoadVersion(version);
  if (!state.ok()) return ToGrpcStatus(state.status());
  core::StatusOr<std::shared_ptr<const MapSnapshot>> loaded =
      LoadSnapshot(*ctx.maps, *ctx.store, *state);
  if (!loaded.ok()) return ToGrpcStatus(loaded.status());
  *out = std::move(loaded).value();
  return grpc::Status::OK;
}

// The cells of the request's region (all without one); INVALID_ARGUMENT when it misses the map.
grpc::Status WindowOfRequest(const core::terrain::ElevationMap& map,
                             const v1::GetElevationMapRequest& request,
                             api::CellWindow* window) {
  *window = api::WholeGrid(map.grid);
  if (!request.has_region()) return grpc::Status::OK;
  Eigen::Vector2d min, max;
  core::Status valid = api::FromProto(request.region(), &min, &max);
  if (!valid.ok()) return ToGrpcStatus(valid);
  core::StatusOr<api::CellWindow> overlap = core::terrain::CellsOverlapping(map.grid, min, max);
  if (!overlap.ok()) return ToGrpcStatus(overlap.status());
  *window = *overlap;
  if (window->cell_count() > 0) return grpc::Status::OK;
  const core::terrain::GridGeometry& g = map.grid;
  return grpc::Status(
      grpc::StatusCode::INVALID_ARGUMENT,
      "the region does not overlap the elevation map, which covers x " + Metres(g.origin.x()) +
          ".." + Metres(g.origin.x() + g.width * g.resolution) + ", y " + Metres(g.origin.y()) +
          ".." + Metres(g.origin.y() + g.height * g.resolution));
}

// RESOURCE_EXHAUSTED when the window's layers would not fit in one message.
grpc::Status CheckSize(const ServiceContext& ctx, const api::CellWindow& window,
                       double resolution) {
  const int64_t max_cells = (ctx.config.max_message_bytes - kResponseOverhead) / kBytesPerCell;
  if (window.cell_count() <= max_cells) return grpc::Status::OK;
  const double side = std::sqrt(static_cast<double>(max_cells)) * resolution;
  return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                      "the region has " + std::to_string(window.cell_count()) +
                          " cells, more than the " + std::to_string(max_cells) +
                          " one response can carry (max_message_bytes " +
                          std::to_string(ctx.config.max_message_bytes) +
                          "); ask for smaller regions, e.g. squares of " + Metres(side) + " m");
}

}  // namespace

grpc::Status HandleGetElevationMap(ServiceContext& ctx, const v1::GetElevationMapRequest& request,
                                   v1::GetElevationMapResponse* response) {
  std::shared_ptr<const MapSnapshot> snap;
  if (grpc::Status s = SnapshotOf(ctx, request.version(), &snap); !s.ok()) return s;
  if (!snap->elevation) {
    return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                        snap->version == 0 ? "the map is empty: no session has been merged yet"
                                           : "map version " + std::to_string(snap->version) +
                                                 " has no elevation map");
  }
  api::CellWindow window;
  if (grpc::Status s = WindowOfRequest(*snap->elevation, request, &window); !s.ok()) return s;
  if (grpc::Status s = CheckSize(ctx, window, snap->elevation->grid.resolution); !s.ok()) return s;
  response->set_version(snap->version);
  api::ToProto(*snap->elevation, window, response);
  return grpc::Status::OK;
}

}  // namespace exomap::server
