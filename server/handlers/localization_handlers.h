#pragma once
// The localization handlers of MapService: Localize and TrackSession. Both answer from the
// MapView snapshot current when each keyframe arrives and never modify the map.

#include <grpcpp/grpcpp.h>
#include <grpcpp/support/sync_stream.h>

#include "exomap/v1/map_service.grpc.pb.h"
#include "server/service_context.h"

namespace exomap::server {

// MapService.Localize: where the request's keyframes are in the head version's map.
grpc::Status HandleLocalize(ServiceContext& ctx, const v1::LocalizeRequest& request,
                            v1::LocalizeResponse* response);

// MapService.TrackSession: answers every streamed keyframe with T_map_odom fused over the
// newest keyframes, until the client closes its side.
grpc::Status HandleTrackSession(
    ServiceContext& ctx, grpc::ServerContext* rpc,
    grpc::ServerReaderWriter<v1::TrackSessionResponse, v1::TrackSessionRequest>* stream);

}  // namespace exomap::server
