#include "server/grpc_status.h"

#include "api/grpc_status.h"
#include "server/client_text.h"

namespace exomap::server {

grpc::Status ToGrpcStatus(const core::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return api::ToGrpcStatus(core::Status(status.code(), BoundedMessage(status.message())));
}

}  // namespace exomap::server
