#pragma once
// The controller library's "where am I": MapService.Localize and TrackSession, and a
// Navigator that keeps the exoskeleton's odometry frame placed in the map (T_map_odom),
// plans from "here" and re-plans when the map changes (docs/localization.md).

#include <grpcpp/grpcpp.h>

#include <Eigen/Geometry>
#include <chrono>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "api/localize_query.h"
#include "client/navigation_client.h"
#include "core/common/status.h"
#include "core/localization/localizer.h"
#include "core/session/session.h"

namespace exomap::v1 {
class TrackSessionRequest;
class TrackSessionResponse;
}  // namespace exomap::v1

namespace exomap::client {

struct MapStub;  // the generated stub, defined in client/stubs.h

using api::LocalizeKeyframe;  // one query keyframe (api/localize_query.h)

// A bundle's keyframe as a query (header from ReadBundleHeader): its colour and depth PNGs,
// and its vertex pose in the bundle's own frame as T_odom_base.
core::StatusOr<LocalizeKeyframe> QueryFromBundle(const std::filesystem::path& dir,
                                                 const core::SessionHeader& header,
                                                 int64_t vertex_id);

// The server's answer and the map version it is in.
struct LocalizeAnswer {
  int64_t version = 0;
  core::localization::Localization result;
  bool localized() const { return result.localized(); }
};

// A TrackSession stream: send keyframes one at a time, each answered in turn.
class TrackingStream {
 public:
  ~TrackingStream();
  // Sends a keyframe (T_odom_base required) and waits for its answer. After an error the
  // stream is over; Finish() gives the server's status.
  core::StatusOr<LocalizeAnswer> Send(const LocalizeKeyframe& keyframe);
  // Closes the stream and returns how it ended.
  core::Status Finish();

 private:
  friend class LocalizationClient;
  TrackingStream() = default;

  std::unique_ptr<grpc::ClientContext> context_;
  std::unique_ptr<grpc::ClientReaderWriter<v1::TrackSessionRequest, v1::TrackSessionResponse>>
      stream_;
  core::CameraCalibration camera_;
  bool camera_sent_ = false;
  bool finished_ = false;
};

class LocalizationClient {
 public:
  // A client on an existing channel (e.g. ExomapClient::channel()).
  explicit LocalizationClient(std::shared_ptr<grpc::Channel> channel,
                              std::chrono::milliseconds timeout = std::chrono::seconds(10));
  ~LocalizationClient();

  // Localizes the keyframes (oldest first; the answer's pose is the last one's) taken with
  // `camera`. NOT_LOCALIZED is an ok answer; errors are the server's.
  core::StatusOr<LocalizeAnswer> Localize(const std::vector<LocalizeKeyframe>& keyframes,
                                          const core::CameraCalibration& camera);

  // Opens a TrackSession stream for keyframes taken with `camera`.
  std::unique_ptr<TrackingStream> Track(const core::CameraCalibration& camera);

 private:
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<MapStub> stub_;
  std::chrono::milliseconds timeout_;
};

// What a controller runs: feeds its keyframes to a TrackSession stream, keeps the newest
// LOCALIZED T_map_odom (a NOT_LOCALIZED answer keeps the previous one), and plans from the
// body's current map pose.
class Navigator {
 public:
  Navigator(LocalizationClient& localization, NavigationClient& navigation,
            const core::CameraCalibration& camera);

  // Streams one keyframe; on LOCALIZED, T_map_odom and "here" are updated (and the
  // re-planner's start, when one runs). Returns the server's answer.
  core::StatusOr<LocalizeAnswer> AddKeyframe(const LocalizeKeyframe& keyframe);

  // The odometry frame in the map frame; nullopt until the first LOCALIZED answer.
  std::optional<Eigen::Isometry3d> T_map_odom() const;
  // The base's map pose at odometry pose T_odom_base; nullopt until localized.
  std::optional<Eigen::Isometry3d> MapPoseOf(const core::Pose& T_odom_base) const;
  // The newest keyframe's map pose; nullopt until localized.
  std::optional<Eigen::Isometry3d> Here() const;

  // A path from here to `goal`; FailedPrecondition before the first LOCALIZED answer.
  core::StatusOr<PlanResult> PlanFromHere(const PlanGoal& goal);

  // Plans from here to `goal` now and after every map event, until StopReplanning(); the
  // start follows AddKeyframe. Blocks: run it on a thread of its own.
  core::Status RunReplanning(const PlanGoal& goal, Replanner::PlanCallback on_plan);
  // Ends RunReplanning from any thread, now or as soon as it starts.
  void StopReplanning();

  // Ends the tracking stream (call before destruction to see how it ended).
  core::Status Finish();

 private:
  LocalizationClient& localization_;
  NavigationClient& navigation_;
  core::CameraCalibration camera_;
  std::unique_ptr<TrackingStream> stream_;
  mutable std::mutex mutex_;
  std::optional<Eigen::Isometry3d> T_map_odom_;
  Eigen::Isometry3d T_odom_newest_ = Eigen::Isometry3d::Identity();
  Replanner* replanner_ = nullptr;  // the running re-planner, if any
  bool stop_requested_ = false;
};

}  // namespace exomap::client
