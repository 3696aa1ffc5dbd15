#pragma once
// The generated gRPC stubs behind the client library's classes, private to the library's .cc
// files: the public headers name them only by these forward-declared wrappers (the
// generated Stub classes are nested and final, so they cannot be forward-declared or derived
// from), so an application including client/*.h does not get the generated headers.

#include <grpcpp/grpcpp.h>

#include <memory>

#include "exomap/v1/admin_service.grpc.pb.h"
#include "exomap/v1/map_service.grpc.pb.h"
#include "exomap/v1/session_service.grpc.pb.h"

namespace exomap::client {

// exomap.v1.SessionService's stub.
struct SessionStub {
  explicit SessionStub(const std::shared_ptr<grpc::Channel>& channel)
      : rpc(v1::SessionService::NewStub(channel)) {}
  std::unique_ptr<v1::SessionService::Stub> rpc;
};

// exomap.v1.AdminService's stub.
struct AdminStub {
  explicit AdminStub(const std::shared_ptr<grpc::Channel>& channel)
      : rpc(v1::AdminService::NewStub(channel)) {}
  std::unique_ptr<v1::AdminService::Stub> rpc;
};

// exomap.v1.MapService's stub.
struct MapStub {
  explicit MapStub(const std::shared_ptr<grpc::Channel>& channel)
      : rpc(v1::MapService::NewStub(channel)) {}
  std::unique_ptr<v1::MapService::Stub> rpc;
};

}  // namespace exomap::client
