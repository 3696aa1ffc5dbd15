#include <chrono>

#include "api/event_convert.h"
#include "server/handlers/navigation_handlers.h"
#include "server/map_view.h"

namespace exomap::server {
namespace {

// How often a waiting watch checks for cancellation and shutdown.
constexpr std::chrono::milliseconds kPollInterval(200);

// The "current" event a watch from sequence 0 starts with: the head version as it is now.
MapEvent CurrentEvent(const MapView& view) {
  MapEvent e;
  e.sequence = view.LastSequence();
  e.version = view.Current()->version;
  e.kind = core::merge::MapEventKind::kCurrent;
  return e;
}

}  // namespace

grpc::Status HandleWatchMap(ServiceContext& ctx, grpc::ServerContext* rpc,
                            const v1::WatchMapRequest& request,
                            grpc::ServerWriter<v1::MapEvent>* writer) {
  if (request.after_sequence() < 0) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "after_sequence must be >= 0");
  }
  const MapView& view = *ctx.map_view;
  int64_t after = request.after_sequence();
  v1::MapEvent message;
  if (after == 0) {
    const MapEvent current = CurrentEvent(view);
    api::ToProto(current, &message);
    if (!writer->Write(message)) return grpc::Status::OK;
    after = current.sequence;
  }
  while (true) {
    std::optional<MapEvent> event = view.WaitForEvent(after, std::chrono::steady_clock::now() + kPollInterval);
    if (rpc->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "watch cancelled");
    if (ctx.shutting_down) {
      return grpc::Status(grpc::StatusCode::UNAVAILABLE, "exomapd is shutting down");
    }
    if (!event) continue;
    message.Clear();
    api::ToProto(*event, &message);
    if (!writer->Write(message)) return grpc::Status::OK;  // the client has gone
    after = event->sequence;
  }
}

}  // namespace exomap::server
