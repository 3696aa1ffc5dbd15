#pragma once
// SessionService.WatchSession and the MapService handlers.

#include <grpcpp/grpcpp.h>
#include <grpcpp/support/sync_stream.h>

#include "exomap/v1/map_service.grpc.pb.h"
#include "exomap/v1/session_service.grpc.pb.h"
#include "server/service_context.h"

namespace exomap::server {

// Streams a session's merge progress until its merge has ended (or the client goes away,
// or the server shuts down).
grpc::Status HandleWatchSession(ServiceContext& ctx, grpc::ServerContext* rpc,
                                const v1::WatchSessionRequest& request,
                                grpc::ServerWriter<v1::MergeProgress>* writer);

// MapService.GetTrajectory: a merged session's optimised poses at the head version and the
// merge-made edges (inter-session edges, merge-found loops) with an end in it.
grpc::Status HandleGetTrajectory(ServiceContext& ctx, const v1::GetTrajectoryRequest& request,
                                 v1::GetTrajectoryResponse* response);

}  // namespace exomap::server
