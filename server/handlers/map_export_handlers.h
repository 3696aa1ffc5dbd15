#pragma once
// MapService.GetChanges and MapService.ExportMap: a version's removed/added voxels and its
// lifelong octree as a file, read from the version's stored octree blobs.

#include <grpcpp/grpcpp.h>

#include "exomap/v1/map_service.grpc.pb.h"
#include "server/service_context.h"

namespace exomap::server {

// The removed and added voxel centres of one version (0 = head).
grpc::Status HandleGetChanges(ServiceContext& ctx, const v1::GetChangesRequest& request,
                              v1::GetChangesResponse* response);

// Streams one version's lifelong octree as .bt or PLY bytes in chunks of at most 1 MiB.
grpc::Status HandleExportMap(ServiceContext& ctx, grpc::ServerContext* rpc,
                             const v1::ExportMapRequest& request,
                             grpc::ServerWriter<v1::MapChunk>* writer);

}  // namespace exomap::server
