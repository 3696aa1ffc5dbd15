#pragma once
// The one mapping from core::Status to gRPC status codes.

#include <grpcpp/support/status.h>

#include "core/common/status.h"

namespace exomap::server {

// Returns the gRPC status for a core status; the message is kept as is.
grpc::Status ToGrpcStatus(const core::Status& status);

}  // namespace exomap::server
