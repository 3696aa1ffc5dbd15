#pragma once
// Server reflection, version 1 (grpc.reflection.v1.ServerReflection), for the tools that ask
// for it first (grpcurl, Postman, newer grpc_cli). gRPC 1.51 serves only v1alpha; the two
// protocols have the same messages under different package names, so each v1 request is
// passed, as its bytes, to the server's own v1alpha service over an in-process channel, and
// its answer passed back the same way.

#include <grpcpp/grpcpp.h>

#include <memory>
#include <mutex>

#include "grpc/reflection/v1/reflection.grpc.pb.h"

namespace exomap::server {

class ReflectionV1Service final : public grpc::reflection::v1::ServerReflection::Service {
 public:
  // The channel to this server's v1alpha reflection (grpc::Server::InProcessChannel), set
  // once the server is built and before it takes calls; UNAVAILABLE until then.
  void set_backend(std::shared_ptr<grpc::Channel> channel);

  grpc::Status ServerReflectionInfo(
      grpc::ServerContext* rpc,
      grpc::ServerReaderWriter<grpc::reflection::v1::ServerReflectionResponse,
                               grpc::reflection::v1::ServerReflectionRequest>* stream) override;

 private:
  std::shared_ptr<grpc::Channel> Backend();

  std::mutex mutex_;
  std::shared_ptr<grpc::Channel> backend_;  // guarded by mutex_
};

}  // namespace exomap::server
