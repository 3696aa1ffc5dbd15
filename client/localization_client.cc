#include "client/localization_client.h"

#include <algorithm>

#include "api/grpc_status.h"
#include "api/localization_convert.h"
#include "api/session_convert.h"
#include "client/bundle/bundle.h"
#include "client/exomap_client.h"
#include "client/stubs.h"

namespace exomap::client {
namespace {

// The answer a response carries.
LocalizeAnswer AnswerOf(const v1::LocalizeResponse& response) {
  LocalizeAnswer answer;
  answer.result = api::FromProto(response, &answer.version);
  return answer;
}

}  // namespace

core::StatusOr<LocalizeKeyframe> QueryFromBundle(const std::filesystem::path& dir,
                                                 const core::SessionHeader& header,
                                                 int64_t vertex_id) {
  const auto vertex = std::find_if(header.vertices.begin(), header.vertices.end(),
                                   [&](const core::Vertex& v) { return v.id == vertex_id; });
  if (vertex == header.vertices.end()) {
    return core::NotFound(dir.string() + ": the bundle has no vertex " + std::to_string(vertex_id));
  }
  auto keyframe = ReadBundleKeyframe(dir, header, vertex_id);
  if (!keyframe.ok()) return keyframe.status();
  LocalizeKeyframe query;
  query.color_png = std::move(keyframe->color_png);
  query.depth_png = std::move(keyframe->depth_png);
  query.T_odom_base = vertex->T_m_b;
  query.timestamp = vertex->timestamp;
  return query;
}

TrackingStream::~TrackingStream() {
  if (!finished_) Finish();
}

core::StatusOr<LocalizeAnswer> TrackingStream::Send(const LocalizeKeyframe& keyframe) {
  if (finished_) return core::FailedPrecondition("the tracking stream has ended");
  if (!keyframe.T_odom_base) {
    return core::InvalidArgument("a tracked keyframe needs its odometry pose (T_odom_base)");
  }
  v1::TrackSessionRequest request;
  if (!camera_sent_) api::ToProto(camera_, request.mutable_camera());
  api::ToProto(keyframe, request.mutable_keyframe());
  v1::TrackSessionResponse response;
  if (!stream_->Write(request) || !stream_->Read(&response)) {
    core::Status ended = Finish();
    return ended.ok() ? core::Status(core::StatusCode::kUnavailable, "the tracking stream closed")
                     : ended;
  }
  camera_sent_ = true;
  return AnswerOf(response.localization());
}

core::Status TrackingStream::Finish() {
  if (finished_) return core::Status::Ok();
  finished_ = true;
  stream_->WritesDone();
  v1::TrackSessionResponse ignored;
  while (stream_->Read(&ignored)) {
  }
  grpc::Status status = stream_->Finish();
  return status.ok() ? core::Status::Ok() : api::FromGrpcStatus(status);
}

LocalizationClient::LocalizationClient(std::shared_ptr<grpc::Channel> channel,
                                       std::chrono::milliseconds timeout)
    : channel_(std::move(channel)), stub_(std::make_unique<MapStub>(channel_)), timeout_(timeout) {}

LocalizationClient::~LocalizationClient() = default;

core::StatusOr<LocalizeAnswer> LocalizationClient::Localize(
    const std::vector<LocalizeKeyframe>& keyframes, const core::CameraCalibration& camera) {
  v1::LocalizeRequest request;
  api::ToProto(camera, request.mutable_camera());
  for (const LocalizeKeyframe& k : keyframes) api::ToProto(k, request.add_keyframes());
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + timeout_);
  v1::LocalizeResponse response;
  grpc::Status status = stub_->rpc->Localize(&context, request, &response);
  if (!status.ok()) return api::FromGrpcStatus(status);
  return AnswerOf(response);
}

std::unique_ptr<TrackingStream> LocalizationClient::Track(const core::CameraCalibration& camera) {
  std::unique_ptr<TrackingStream> stream(new TrackingStream());
  stream->context_ = std::make_unique<grpc::ClientContext>();
  stream->camera_ = camera;
  stream->stream_ = stub_->rpc->TrackSession(stream->context_.get());
  return stream;
}

Navigator::Navigator(LocalizationClient& localization, NavigationClient& navigation,
                     const core::CameraCalibration& camera)
    : localization_(localization), navigation_(navigation), camera_(camera) {}

core::StatusOr<LocalizeAnswer> Navigator::AddKeyframe(const LocalizeKeyframe& keyframe) {
  if (!stream_) stream_ = localization_.Track(camera_);
  auto answer = stream_->Send(keyframe);
  if (!answer.ok()) {
    stream_.reset();  // the next keyframe opens a new stream
    return answer;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  T_odom_newest_ = keyframe.T_odom_base->ToIsometry();
  if (answer->localized()) T_map_odom_ = answer->result.T_map_odom;
  if (replanner_ && T_map_odom_) {
    const Eigen::Vector3d here = (*T_map_odom_ * T_odom_newest_).translation();
    replanner_->SetStart(here.head<2>());
  }
  return answer;
}

std::optional<Eigen::Isometry3d> Navigator::T_map_odom() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return T_map_odom_;
}

std::optional<Eigen::Isometry3d> Navigator::MapPoseOf(const core::Pose& T_odom_base) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!T_map_odom_) return std::nullopt;
  return *T_map_odom_ * T_odom_base.ToIsometry();
}

std::optional<Eigen::Isometry3d> Navigator::Here() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!T_map_odom_) return std::nullopt;
  return *T_map_odom_ * T_odom_newest_;
}

core::StatusOr<PlanResult> Navigator::PlanFromHere(const PlanGoal& goal) {
  const std::optional<Eigen::Isometry3d> here = Here();
  if (!here) return core::FailedPrecondition("not localized yet: no map pose to plan from");
  return navigation_.PlanTo(here->translation().head<2>(), goal);
}

core::Status Navigator::RunReplanning(const PlanGoal& goal, Replanner::PlanCallback on_plan) {
  const std::optional<Eigen::Isometry3d> here = Here();
  if (!here) return core::FailedPrecondition("not localized yet: no map pose to plan from");
  Replanner replanner(navigation_, here->translation().head<2>(), goal, std::move(on_plan));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    replanner_ = &replanner;
    if (stop_requested_) replanner.Stop();
  }
  core::Status ended = replanner.Run();
  std::lock_guard<std::mutex> lock(mutex_);
  replanner_ = nullptr;
  return ended;
}

void Navigator::StopReplanning() {
  std::lock_guard<std::mutex> lock(mutex_);
  stop_requested_ = true;
  if (replanner_) replanner_->Stop();
}

core::Status Navigator::Finish() {
  if (!stream_) return core::Status::Ok();
  core::Status ended = stream_->Finish();
  stream_.reset();
  return ended;
}

}  // namespace exomap::client
