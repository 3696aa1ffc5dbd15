#pragma once
// The small unary handlers of SessionService and AdminService.

#include <grpcpp/grpcpp.h>

#include "exomap/v1/admin_service.pb.h"
#include "exomap/v1/session_service.pb.h"
#include "server/call_deadline.h"
#include "server/service_context.h"

namespace exomap::server {

// SessionService.GetSession: the summary, and the header when include_graph is set.
grpc::Status HandleGetSession(ServiceContext& ctx, const v1::GetSessionRequest& request,
                              v1::GetSessionResponse* response);

// AdminService.ListSessions: one page in upload order.
grpc::Status HandleListSessions(ServiceContext& ctx, const v1::ListSessionsRequest& request,
                                v1::ListSessionsResponse* response);

// AdminService.DeleteSession: removes the session and all its data; nothing once `deadline`
// has passed.
grpc::Status HandleDeleteSession(ServiceContext& ctx, const v1::DeleteSessionRequest& request,
                                 CallDeadline deadline, v1::DeleteSessionResponse* response);

}  // namespace exomap::server
