#include "server/handlers/version_handlers.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "api/map_convert.h"
#include "api/session_convert.h"
#include "server/client_text.h"
#include "server/grpc_status.h"
#include "server/map_view.h"
#include "server/merge_job.h"
#include "server/merge_queue.h"
#include "server/session_id.h"

namespace exomap::server {
namespace {

// Tells watchers of the rolled-back sessions that their merge is undone.
void PublishRolledBack(ServiceContext& ctx, const core::RollbackResult& result) {
  for (const std::string& id : result.rolled_back_sessions) {
    MergeProgress e;
    e.session_id = id;
    e.stage = core::merge::MergeStage::kDone;
    e.fraction = 1;
    e.state = core::SessionState::kRolledBack;
    e.reason = "rolled back to version " + std::to_string(result.head);
    e.done = true;
    ctx.merges->board().Publish(e);
  }
}

// Whether a session may be merged again; asked on the merge worker between merges, where a
// session in state merging is one whose merge an earlier exomapd cut off.
bool CanRemerge(core::SessionState state) {
  return state == core::SessionState::kRolledBack || state == core::SessionState::kRejected ||
         state == core::SessionState::kMerging;
}

}  // namespace

grpc::Status HandleListVersions(ServiceContext& ctx, const v1::ListVersionsRequest&,
                                v1::ListVersionsResponse* response) {
  core::StatusOr<std::vector<core::MapVersionInfo>> versions = ctx.maps->ListVersions();
  if (!versions.ok()) return ToGrpcStatus(versions.status());
  for (const core::MapVersionInfo& v : *versions) {
    api::ToProto(v, response->add_versions());
    if (v.is_head) response->set_head(v.version);
  }
  return grpc::Status::OK;
}

grpc::Status HandleRollback(ServiceContext& ctx, const v1::RollbackRequest& request,
                            CallDeadline deadline, v1::RollbackResponse* response) {
  core::RollbackResult result;
  core::Status status = ctx.merges->RunExclusive([&]() -> core::Status {
    EXOMAP_RETURN_IF_ERROR(CheckDeadline(
        deadline, "the rollback to version " + std::to_string(request.to_version())));
    core::StatusOr<core::RollbackResult> rolled = ctx.maps->Rollback(request.to_version());
    if (!rolled.ok()) return rolled.status();
    result = std::move(rolled).value();
    if (result.head == result.previous_head) return core::Status::Ok();  // already there
    core::Status reloaded = ctx.merge_job->ReloadHead();
    if (!reloaded.ok()) {
      return core::Internal("rolled back to version " + std::to_string(result.head) +
                            ", but the merge index could not be rebuilt (restart exomapd): " +
                            reloaded.message());
    }
    ctx.merge_job->PublishHead(core::merge::MapEventKind::kRolledBack, "", {});
    return core::Status::Ok();
  });
  if (!status.ok()) return ToGrpcStatus(status);
  if (result.head != result.previous_head) {
    PublishRolledBack(ctx, result);
    spdlog::info("rolled back from map version {} to {}: {} sessions rolled back",
                 result.previous_head, result.head, result.rolled_back_sessions.size());
  }
  response->set_previous_head(result.previous_head);
  response->set_head(result.head);
  for (const std::string& id : result.rolled_back_sessions) response->add_rolled_back_sessions(id);
  return grpc::Status::OK;
}

grpc::Status HandleRemergeSession(ServiceContext& ctx, const v1::RemergeSessionRequest& request,
                                  CallDeadline deadline, v1::RemergeSessionResponse* response) {
  std::string id;
  if (grpc::Status s = SessionIdOfRequest(request.id(), "id", &id); !s.ok()) return s;
  core::SessionSummary summary;
  core::Status status = ctx.merges->RunExclusive([&]() -> core::Status {
    core::StatusOr<core::SessionSummary> stored = ctx.store->GetSessionSummary(id);
    if (!stored.ok()) return stored.status();
    if (!CanRemerge(stored->state)) {
      return core::FailedPrecondition(
          "session " + id + " is " + core::SessionStateName(stored->state) +
          "; only rolled_back or rejected sessions (or one left merging by an interrupted "
          "merge) can be merged again");
    }
    EXOMAP_RETURN_IF_ERROR(CheckDeadline(deadline, "the remerge of session " + id));
    EXOMAP_RETURN_IF_ERROR(ctx.store->SetSessionState(id, core::SessionState::kReceived, ""));
    summary = std::move(stored).value();
    summary.state = core::SessionState::kReceived;
    summary.reason.clear();
    return core::Status::Ok();
  });
  if (!status.ok()) return ToGrpcStatus(status);
  ctx.merges->Enqueue(id);
  spdlog::info("session {} '{}' queued to be merged again", id, ClientText(summary.name));
  api::ToProto(summary, response->mutable_session());
  return grpc::Status::OK;
}

grpc::Status HandleRetrainVocabulary(ServiceContext& ctx, const v1::RetrainVocabularyRequest&,
                                     v1::RetrainVocabularyResponse* response) {
  RetrainResult result;
  core::Status status = ctx.merges->RunExclusive([&]() -> core::Status {
    core::StatusOr<RetrainResult> retrained = ctx.merge_job->RetrainVocabulary();
    if (!retrained.ok()) return retrained.status();
    result = *retrained;
    return core::Status::Ok();
  });
  if (!status.ok()) return ToGrpcStatus(status);
  response->set_words(result.words);
  response->set_training_sessions(result.training_sessions);
  response->set_keyframes_reindexed(result.keyframes_reindexed);
  response->set_keyframes_indexed(result.keyframes_indexed);
  response->set_seconds(result.seconds);
  return grpc::Status::OK;
}

}  // namespace exomap::server
