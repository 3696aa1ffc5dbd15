#pragma once
// The navigation handlers of MapService: PlanPath, WatchMap, GetElevationMap. Each answers
// from the MapView snapshot current when the call arrives.

#include <grpcpp/grpcpp.h>
#include <grpcpp/support/sync_stream.h>

#include "exomap/v1/map_service.grpc.pb.h"
#include "server/service_context.h"

namespace exomap::server {

// MapService.PlanPath: a path on the head version, or a status saying why there is none,
// by the call's deadline capped at config.plan_timeout_seconds.
grpc::Status HandlePlanPath(ServiceContext& ctx, grpc::ServerContext* rpc,
                            const v1::PlanPathRequest& request, v1::PlanPathResponse* response);

// MapService.WatchMap: streams map events until the client cancels or the server shuts down.
grpc::Status HandleWatchMap(ServiceContext& ctx, grpc::ServerContext* rpc,
                            const v1::WatchMapRequest& request,
                            grpc::ServerWriter<v1::MapEvent>* writer);

// MapService.GetElevationMap: the layers of a region of a version's elevation map, within
// the message size limit.
grpc::Status HandleGetElevationMap(ServiceContext& ctx, const v1::GetElevationMapRequest& request,
                                   v1::GetElevationMapResponse* response);

}  // namespace exomap::server
