#pragma once

#include <grpcpp/grpcpp.h>
#include <grpcpp/support/sync_stream.h>

#include "exomap/v1/session_service.grpc.pb.h"
#include "server/service_context.h"

namespace exomap::server {

// SessionService.UploadSession: reads header then keyframes, validates each as it arrives,
// and stores the whole session in one transaction only after the stream ended cleanly.
// A cancelled or broken stream stores nothing. The messages arrive as bytes and are parsed
// here (SessionServiceImpl registers the method so): gRPC 1.51's sync reader, on bytes
// that are not an UploadSessionRequest, drops the parse error and reports the end of the
// stream, so the client would hear "empty stream" instead of what was wrong.
grpc::Status HandleUploadSession(ServiceContext& ctx, grpc::ServerContext* rpc,
                                 grpc::ServerReader<grpc::ByteBuffer>* reader,
                                 v1::UploadSessionResponse* response);

}  // namespace exomap::server
