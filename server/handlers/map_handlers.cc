#include "server/handlers/map_handlers.h"

#include "api/event_convert.h"
#include "api/map_convert.h"
#include "api/session_convert.h"
#include "server/grpc_status.h"
#include "server/merge_queue.h"
#include "server/session_id.h"

namespace exomap::server {
namespace {

bool IsTerminal(core::SessionState state) {
  return state == core::SessionState::kMerged || state == core::SessionState::kRejected ||
         state == core::SessionState::kDisconnected || state == core::SessionState::kRolledBack;
}

// The final event of a session whose merge ended before anyone watched (e.g. before a restart).
MergeProgress FinalEventFromStore(const core::SessionSummary& s) {
  MergeProgress e;
  e.session_id = s.id;
  e.stage = core::merge::MergeStage::kDone;
  e.fraction = 1;
  e.state = s.state;
  e.reason = s.reason;
  e.keyframes_done = s.keyframe_count;
  e.done = true;
  return e;
}

}  // namespace

grpc::Status HandleWatchSession(ServiceContext& ctx, grpc::ServerContext* rpc,
                                const v1::WatchSessionRequest& request,
                                grpc::ServerWriter<v1::MergeProgress>* writer) {
  std::string id;
  if (grpc::Status s = SessionIdOfRequest(request.id(), "id", &id); !s.ok()) return s;
  core::StatusOr<core::SessionSummary> summary = ctx.store->GetSessionSummary(id);
  if (!summary.ok()) return ToGrpcStatus(summary.status());
  MergeProgress event;
  int64_t seq = 0;
  ProgressBoard& board = ctx.merges->board();
  if (!board.Latest(id, &event, &seq)) {
    if (IsTerminal(summary->state)) {
      event = FinalEventFromStore(*summary);
    } else {
      event.session_id = id;  // stored, its merge not yet started
      event.state = summary->state;
    }
  }
  v1::MergeProgress message;
  while (true) {
    api::ToProto(event, &message);
    if (!writer->Write(message) || event.done) return grpc::Status::OK;
    while (!board.WaitNewer(id, seq, std::chrono::milliseconds(200), &event, &seq)) {
      if (rpc->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "watch cancelled");
      if (ctx.shutting_down) {
        return grpc::Status(grpc::StatusCode::UNAVAILABLE,
                            "exomapd is shutting down; the merge resumes when it restarts");
      }
    }
  }
}

grpc::Status HandleGetTrajectory(ServiceContext& ctx, const v1::GetTrajectoryRequest& request,
                                 v1::GetTrajectoryResponse* response) {
  std::string id;
  if (grpc::Status s = SessionIdOfRequest(request.session_id(), "session_id", &id); !s.ok()) {
    return s;
  }
  core::StatusOr<core::SessionHeader> header = ctx.store->GetSessionHeader(id);
  if (!header.ok()) return ToGrpcStatus(header.status());
  core::StatusOr<core::MapState> head = ctx.maps->LoadHead();
  if (!head.ok()) return ToGrpcStatus(head.status());
  response->set_session_id(id);
  response->set_map_version(head->version);
  response->set_disconnected(head->disconnected.count(id) > 0);
  for (const core::Vertex& v : header->vertices) {
    auto pose = head->poses.find({id, v.id});
    if (pose == head->poses.end()) {
      return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                          "session " + id + " is not part of map version " +
                              std::to_string(head->version) + " (not merged yet, or rejected)");
    }
    v1::StampedPose* out = response->add_poses();
    out->set_vertex_id(v.id);
    out->set_timestamp(v.timestamp);
    api::ToProto(pose->second, out->mutable_pose());
  }
  for (const core::InterSessionEdge& e : head->inter_session_edges) {
    if (e.from_session == id || e.to_session == id) api::ToProto(e, response->add_map_edges());
  }
  return grpc::Status::OK;
}

}  // namespace exomap::server
