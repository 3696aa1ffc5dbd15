#include "server/handlers/session_handlers.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "api/session_convert.h"
#include "server/client_text.h"
#include "server/grpc_status.h"
#include "server/merge_queue.h"
#include "server/session_id.h"

namespace exomap::server {
namespace {

constexpr int kDefaultPageSize = 100;
constexpr int kMaxPageSize = 1000;

// Deletes a session left merging by a merge that is not running (an earlier exomapd cut it
// off): on the merge worker between merges, so that no merge can be running, the session
// is marked rejected and then deleted as any other. A session whose merge ended meanwhile
// is deleted as it now is.
core::Status DeleteAfterInterruptedMerge(ServiceContext& ctx, const std::string& id,
                                         CallDeadline deadline) {
  return ctx.merges->RunExclusive([&]() -> core::Status {
    core::StatusOr<core::SessionSummary> now = ctx.store->GetSessionSummary(id);
    if (!now.ok()) return now.status();
    EXOMAP_RETURN_IF_ERROR(CheckDeadline(deadline, "the delete of session " + id));
    if (now->state == core::SessionState::kMerging) {
      EXOMAP_RETURN_IF_ERROR(ctx.store->SetSessionState(
          id, core::SessionState::kRejected, "its merge was cut off; deleted by an admin"));
    }
    return ctx.store->DeleteSession(id);
  });
}

// The summary as clients see it: with the automatic retries the daemon's budget still
// allows a session rejected by the merge's own checks.
core::SessionSummary WithRetriesLeft(core::SessionSummary s, int budget) {
  const bool waiting = s.state == core::SessionState::kRejected && s.retry_may_help;
  s.automatic_retries_left = waiting ? std::max<int64_t>(0, budget - s.automatic_retries) : 0;
  return s;
}

}  // namespace

grpc::Status HandleGetSession(ServiceContext& ctx, const v1::GetSessionRequest& request,
                              v1::GetSessionResponse* response) {
  std::string id;
  if (grpc::Status s = SessionIdOfRequest(request.id(), "id", &id); !s.ok()) return s;
  core::StatusOr<core::SessionSummary> summary = ctx.store->GetSessionSummary(id);
  if (!summary.ok()) return ToGrpcStatus(summary.status());
  api::ToProto(WithRetriesLeft(*summary, ctx.config.automatic_retries),
                   response->mutable_session());
  if (request.include_graph()) {
    core::StatusOr<core::SessionHeader> header = ctx.store->GetSessionHeader(id);
    if (!header.ok()) return ToGrpcStatus(header.status());
    api::ToProto(*header, response->mutable_header());
  }
  return grpc::Status::OK;
}

grpc::Status HandleListSessions(ServiceContext& ctx, const v1::ListSessionsRequest& request,
                                v1::ListSessionsResponse* response) {
  if (request.page_size() < 0) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "page_size must not be negative");
  }
  int page_size = request.page_size() == 0 ? kDefaultPageSize : request.page_size();
  page_size = std::min(page_size, kMaxPageSize);
  core::StatusOr<core::SessionPage> page = ctx.store->ListSessions(page_size, request.page_token());
  if (!page.ok()) return ToGrpcStatus(page.status());
  for (const core::SessionSummary& s : page->sessions) {
    api::ToProto(WithRetriesLeft(s, ctx.config.automatic_retries), response->add_sessions());
  }
  response->set_next_page_token(page->next_page_token);
  return grpc::Status::OK;
}

grpc::Status HandleDeleteSession(ServiceContext& ctx, const v1::DeleteSessionRequest& request,
                                 CallDeadline deadline, v1::DeleteSessionResponse* response) {
  std::string id;
  if (grpc::Status s = SessionIdOfRequest(request.id(), "id", &id); !s.ok()) return s;
  core::StatusOr<core::SessionSummary> summary = ctx.store->GetSessionSummary(id);
  if (!summary.ok()) return ToGrpcStatus(summary.status());
  // The store refuses a session in state merging (checked in the delete's transaction); one
  // whose merge is not running was left so by an interrupted merge and may go.
  const bool interrupted =
      summary->state == core::SessionState::kMerging && !ctx.merges->IsMerging(id);
  core::Status deleted = CheckDeadline(deadline, "the delete of session " + id);
  if (deleted.ok()) {
    deleted = interrupted ? DeleteAfterInterruptedMerge(ctx, id, deadline)
                          : ctx.store->DeleteSession(id);
  }
  if (!deleted.ok()) return ToGrpcStatus(deleted);
  api::ToProto(*summary, response->mutable_deleted());
  spdlog::info("session {} '{}' deleted", summary->id, ClientText(summary->name));
  return grpc::Status::OK;
}

}  // namespace exomap::server
