#pragma once
// The one mapping from core::Status to gRPC status codes.

#include <grpcpp/support/status.h>

#include "core/common/status.h"

namespace exomap::server {

// Returns the gRPC status for a core status. The message, which may embed what a client sent
// (core's validation quotes ids and labels), is made safe by BoundedMessage: no control
// bytes, at most 1 KiB.
grpc::Status ToGrpcStatus(const core::Status& status);

}  // namespace exomap::server
