#pragma once
// The one mapping between core::Status and gRPC's status, both ways: the daemon answers with
// ToGrpcStatus, the client library turns what it receives back with FromGrpcStatus.

#include <grpcpp/support/status.h>

#include "core/common/status.h"

namespace exomap::api {

// The gRPC code of a core code (kInvalidArgument -> INVALID_ARGUMENT, ...).
grpc::StatusCode ToGrpcCode(core::StatusCode code);

// The core code of a gRPC code: FromGrpcCode(ToGrpcCode(c)) == c for every core code;
// OUT_OF_RANGE reads as kInvalidArgument, codes core has no word for as kInternal.
core::StatusCode FromGrpcCode(grpc::StatusCode code);

// The gRPC status for a core status, message as given (the daemon bounds it first:
// server::ToGrpcStatus).
grpc::Status ToGrpcStatus(const core::Status& status);

// The core status a call returned, with the server's message; an UNAVAILABLE without a
// message (no daemon listening) says "exomapd is not reachable".
core::Status FromGrpcStatus(const grpc::Status& status);

}  // namespace exomap::api
