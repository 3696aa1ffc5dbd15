#pragma once
// A unary request whose bytes are not the method's protobuf message gets INVALID_ARGUMENT
// naming the message type, instead of gRPC's own INTERNAL with no text: the caller sent bad
// input, and should be told which message the method expects.

#include <grpcpp/support/server_interceptor.h>

#include <memory>

namespace exomap::server {

// The factory to pass to ServerBuilder::experimental().SetInterceptorCreators.
std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> ParseErrorInterceptors();

}  // namespace exomap::server
