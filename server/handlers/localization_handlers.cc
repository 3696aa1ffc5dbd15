#include "server/handlers/localization_handlers.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <optional>

#include "api/localization_convert.h"
#include "api/session_convert.h"
#include "core/localization/walk_tracker.h"
#include "server/grpc_status.h"
#include "server/idle_watchdog.h"
#include "server/map_view.h"

namespace exomap::server {
namespace {

constexpr int kTrackingWindow = 10;  // keyframes a TrackSession answer is fused from

core::localization::LocalizeOptions OptionsOf(const ServiceContext& ctx) {
  core::localization::LocalizeOptions options;
  options.workers = ctx.config.workers;
  return options;
}

// The head snapshot, or FAILED_PRECONDITION when nothing is merged yet.
core::StatusOr<std::shared_ptr<const MapSnapshot>> LocalizableHead(const ServiceContext& ctx) {
  std::shared_ptr<const MapSnapshot> snapshot = ctx.map_view->Current();
  if (!snapshot->localization || snapshot->localization->empty()) {
    return core::FailedPrecondition("nothing is merged yet: there is no map to localize in");
  }
  return snapshot;
}

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

grpc::Status HandleLocalize(ServiceContext& ctx, const v1::LocalizeRequest& request,
                            v1::LocalizeResponse* response) {
  const auto start = std::chrono::steady_clock::now();
  const core::localization::LocalizeOptions options = OptionsOf(ctx);
  auto keyframes = api::FromProto(request, options.max_keyframes, ctx.config.upload_limits);
  if (!keyframes.ok()) return ToGrpcStatus(keyframes.status());
  auto head = LocalizableHead(ctx);
  if (!head.ok()) return ToGrpcStatus(head.status());
  const MapSnapshot& snapshot = **head;
  auto answer = core::localization::Localize(*keyframes, *snapshot.localization, snapshot.state,
                                             *ctx.store, options);
  if (!answer.ok()) return ToGrpcStatus(answer.status());
  api::ToProto(*answer, snapshot.version, response);
  spdlog::debug("localize: {} keyframe(s), {} at version {} ({:.1f} ms)", keyframes->size(),
                answer->localized() ? "localized"
                                    : core::localization::LocalizeFailureName(answer->failure),
                snapshot.version, MillisecondsSince(start));
  return grpc::Status::OK;
}

grpc::Status HandleTrackSession(
    ServiceContext& ctx, grpc::ServerContext* rpc,
    grpc::ServerReaderWriter<v1::TrackSessionResponse, v1::TrackSessionRequest>* stream) {
  core::localization::WalkTracker tracker(OptionsOf(ctx), kTrackingWindow);
  std::optional<core::CameraCalibration> camera;
  v1::TrackSessionRequest request;
  IdleWatchdog::Watch watch(ctx.track_watchdog, rpc);
  while (!rpc->IsCancelled()) {
    watch.BeginWait();
    const bool received = stream->Read(&request);
    watch.EndWait();
    if (!received) {
      if (watch.timed_out()) return ctx.track_watchdog->status();
      break;
    }
    const int index = static_cast<int>(tracker.keyframes());
    if (request.has_camera()) {
      auto parsed = api::FromProto(request.camera());
      if (!parsed.ok()) return ToGrpcStatus(parsed.status());
      if (core::Status s = core::ValidateCalibration(*parsed, ctx.config.upload_limits); !s.ok()) {
        return ToGrpcStatus(s);
      }
      camera = *parsed;
    }
    if (!camera) return ToGrpcStatus(core::InvalidArgument("the first message needs the camera"));
    if (!request.has_keyframe()) {
      return ToGrpcStatus(core::InvalidArgument("message " + std::to_string(index) +
                                                " holds no keyframe"));
    }
    auto keyframe = api::FromProto(request.keyframe(), *camera, index,
                                       /*need_odometry=*/true, ctx.config.upload_limits);
    if (!keyframe.ok()) return ToGrpcStatus(keyframe.status());
    auto head = LocalizableHead(ctx);
    if (!head.ok()) return ToGrpcStatus(head.status());
    const MapSnapshot& snapshot = **head;
    auto answer = tracker.Add(*keyframe, *snapshot.localization, snapshot.state, *ctx.store);
    if (!answer.ok()) return ToGrpcStatus(answer.status());
    v1::TrackSessionResponse response;
    api::ToProto(*answer, snapshot.version, response.mutable_localization());
    response.set_keyframes(tracker.keyframes());
    response.set_window(tracker.window_size());
    if (!stream->Write(response)) break;  // the client went away
  }
  return grpc::Status::OK;
}

}  // namespace exomap::server
