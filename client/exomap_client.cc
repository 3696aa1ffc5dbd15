#include "client/exomap_client.h"

#include "api/event_convert.h"
#include "api/grpc_status.h"
#include "api/map_convert.h"
#include "api/session_convert.h"
#include "client/bundle/bundle.h"
#include "client/stubs.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace exomap::client {
namespace {

core::StatusOr<UploadResult> ToResult(const v1::UploadSessionResponse& response) {
  core::StatusOr<core::SessionSummary> summary = api::FromProto(response.session());
  if (!summary.ok()) return summary.status();
  return UploadResult{std::move(summary).value(), response.already_stored()};
}

}  // namespace

ExomapClient::ExomapClient(const std::string& address, const ClientOptions& options)
    : ExomapClient(Connection::To(address), options) {}

ExomapClient::ExomapClient(const Connection& connection, const ClientOptions& options)
    : options_(options) {
  channel_ = MakeChannel(connection, options.max_message_bytes);
  sessions_ = std::make_unique<SessionStub>(channel_);
  admin_ = std::make_unique<AdminStub>(channel_);
  maps_ = std::make_unique<MapStub>(channel_);
}

ExomapClient::~ExomapClient() = default;

std::unique_ptr<grpc::ClientContext> ExomapClient::MakeContext(std::chrono::seconds timeout) const {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + timeout);
  return context;
}

core::StatusOr<UploadResult> ExomapClient::UploadBundle(const std::filesystem::path& dir,
                                                        const UploadProgress& progress) {
  core::StatusOr<core::SessionHeader> header = OpenBundle(dir);
  if (!header.ok()) return header.status();
  auto context = MakeContext(options_.upload_timeout);
  v1::UploadSessionResponse response;
  auto writer = sessions_->rpc->UploadSession(context.get(), &response);
  v1::UploadSessionRequest request;
  api::ToProto(*header, request.mutable_header());
  bool open = writer->Write(request);
  const int total = static_cast<int>(header->vertices.size());
  for (int i = 0; open && i < total; ++i) {
    core::StatusOr<core::Keyframe> keyframe =
        ReadBundleKeyframe(dir, *header, header->vertices[i].id);
    if (!keyframe.ok()) {
      context->TryCancel();
      return keyframe.status();
    }
    request.Clear();
    api::ToProto(*keyframe, request.mutable_keyframe());
    open = writer->Write(request);
    if (open && progress) progress(i + 1, total);
  }
  if (open) writer->WritesDone();
  grpc::Status status = writer->Finish();
  if (!status.ok()) return api::FromGrpcStatus(status);
  return ToResult(response);
}

core::StatusOr<UploadResult> ExomapClient::UploadSession(const core::Session& session) {
  auto context = MakeContext(options_.upload_timeout);
  v1::UploadSessionResponse response;
  auto writer = sessions_->rpc->UploadSession(context.get(), &response);
  v1::UploadSessionRequest request;
  api::ToProto(session.header, request.mutable_header());
  bool open = writer->Write(request);
  for (size_t i = 0; open && i < session.keyframes.size(); ++i) {
    request.Clear();
    api::ToProto(session.keyframes[i], request.mutable_keyframe());
    open = writer->Write(request);
  }
  if (open) writer->WritesDone();
  grpc::Status status = writer->Finish();
  if (!status.ok()) return api::FromGrpcStatus(status);
  return ToResult(response);
}

core::StatusOr<SessionDetails> ExomapClient::GetSession(const std::string& id, bool include_graph) {
  auto context = MakeContext(options_.call_timeout);
  v1::GetSessionRequest request;
  request.set_id(id);
  request.set_include_graph(include_graph);
  v1::GetSessionResponse response;
  grpc::Status status = sessions_->rpc->GetSession(context.get(), request, &response);
  if (!status.ok()) return api::FromGrpcStatus(status);
  core::StatusOr<core::SessionSummary> summary = api::FromProto(response.session());
  if (!summary.ok()) return summary.status();
  SessionDetails details{std::move(summary).value(), std::nullopt};
  if (include_graph) {
    core::StatusOr<core::SessionHeader> header = api::FromProto(response.header());
    if (!header.ok()) return header.status();
    details.header = std::move(header).value();
  }
  return details;
}

core::StatusOr<std::vector<core::SessionSummary>> ExomapClient::ListSessions() {
  std::vector<core::SessionSummary> all;
  v1::ListSessionsRequest request;
  request.set_page_size(1000);
  do {
    auto context = MakeContext(options_.call_timeout);
    v1::ListSessionsResponse response;
    grpc::Status status = admin_->rpc->ListSessions(context.get(), request, &response);
    if (!status.ok()) return api::FromGrpcStatus(status);
    for (const v1::SessionSummary& s : response.sessions()) {
      core::StatusOr<core::SessionSummary> summary = api::FromProto(s);
      if (!summary.ok()) return summary.status();
      all.push_back(std::move(summary).value());
    }
    request.set_page_token(response.next_page_token());
  } while (!request.page_token().empty());
  return all;
}

core::StatusOr<core::SessionSummary> ExomapClient::DeleteSession(const std::string& id) {
  auto context = MakeContext(options_.call_timeout);
  v1::DeleteSessionRequest request;
  request.set_id(id);
  v1::DeleteSessionResponse response;
  grpc::Status status = admin_->rpc->DeleteSession(context.get(), request, &response);
  if (!status.ok()) return api::FromGrpcStatus(status);
  return api::FromProto(response.deleted());
}

core::StatusOr<MergeProgress> ExomapClient::WatchSession(
    const std::string& id, const std::function<void(const MergeProgress&)>& on_progress,
    std::chrono::seconds timeout) {
  auto context = MakeContext(timeout);
  v1::WatchSessionRequest request;
  request.set_id(id);
  auto reader = sessions_->rpc->WatchSession(context.get(), request);
  v1::MergeProgress message;
  MergeProgress last;
  while (reader->Read(&message)) {
    last = api::FromProto(message);
    if (on_progress) on_progress(last);
  }
  grpc::Status status = reader->Finish();
  if (!status.ok()) return api::FromGrpcStatus(status);
  if (!last.done) return core::Status(core::StatusCode::kUnavailable, "the watch ended before the merge did");
  return last;
}

core::StatusOr<Trajectory> ExomapClient::GetTrajectory(const std::string& session_id) {
  auto context = MakeContext(options_.call_timeout);
  v1::GetTrajectoryRequest request;
  request.set_session_id(session_id);
  v1::GetTrajectoryResponse response;
  grpc::Status status = maps_->rpc->GetTrajectory(context.get(), request, &response);
  if (!status.ok()) return api::FromGrpcStatus(status);
  Trajectory trajectory{response.map_version(), response.disconnected(), {}, {}};
  for (const v1::StampedPose& p : response.poses()) {
    trajectory.poses.push_back({p.vertex_id(), p.timestamp(), api::FromProto(p.pose())});
  }
  for (const v1::MapEdge& e : response.map_edges()) {
    core::StatusOr<core::InterSessionEdge> edge = api::FromProto(e);
    if (!edge.ok()) return edge.status();
    trajectory.map_edges.push_back(std::move(edge).value());
  }
  return trajectory;
}

core::StatusOr<bool> ExomapClient::IsServing() {
  auto stub = grpc::health::v1::Health::NewStub(channel_);
  auto context = MakeContext(options_.call_timeout);
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  grpc::Status status = stub->Check(context.get(), request, &response);
  if (!status.ok()) return api::FromGrpcStatus(status);
  return response.status() == grpc::health::v1::HealthCheckResponse::SERVING;
}

}  // namespace exomap::client
