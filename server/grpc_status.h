#pragma once
// core::Status to gRPC for the daemon's answers: api::ToGrpcStatus (the one code mapping)
// with the message made safe to send.

#include <grpcpp/support/status.h>

#include "core/common/status.h"

namespace exomap::server {

// Returns the gRPC status for a core status (api::ToGrpcCode). The message, which may embed what a client sent
// (core's validation quotes ids and labels), is made safe by BoundedMessage: no control
// bytes, at most 1 KiB.
grpc::Status ToGrpcStatus(const core::Status& status);

}  // namespace exomap::server
