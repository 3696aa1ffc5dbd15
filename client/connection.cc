#include "client/connection.h"

#include <grpcpp/support/client_interceptor.h>

#include <cstdlib>
#include <vector>

#include "core/common/file_bytes.h"

namespace exomap::client {
namespace {

// Adds "authorization: Bearer TOKEN" to the initial metadata of every call. An interceptor
// rather than call credentials so the token also goes over plaintext loopback channels.
class BearerTokenInterceptor : public grpc::experimental::Interceptor {
 public:
  explicit BearerTokenInterceptor(const std::string& value) : value_(value) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(
            grpc::experimental::InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->insert({"authorization", value_});
    }
    methods->Proceed();
  }

 private:
  const std::string value_;
};

class BearerTokenFactory : public grpc::experimental::ClientInterceptorFactoryInterface {
 public:
  explicit BearerTokenFactory(const std::string& token) : value_("Bearer " + token) {}
  grpc::experimental::Interceptor* CreateClientInterceptor(
      grpc::experimental::ClientRpcInfo*) override {
    return new BearerTokenInterceptor(value_);
  }

 private:
  const std::string value_;  // outlives every interceptor: the channel owns this factory
};

// The file's contents; empty when it cannot be read (CheckConnection reports that first).
std::string ContentsOf(const std::string& path) {
  core::StatusOr<std::string> bytes = core::ReadFileBytes(path);
  return bytes.ok() ? std::move(bytes).value() : std::string();
}

std::shared_ptr<grpc::ChannelCredentials> Credentials(const Connection& c) {
  if (!c.tls()) return grpc::InsecureChannelCredentials();
  grpc::SslCredentialsOptions options;
  options.pem_root_certs = ContentsOf(c.tls_ca);
  if (!c.tls_cert.empty()) {
    options.pem_cert_chain = ContentsOf(c.tls_cert);
    options.pem_private_key = ContentsOf(c.tls_key);
  }
  return grpc::SslCredentials(options);
}

}  // namespace

Connection Connection::To(const std::string& address) {
  Connection connection;
  connection.address = address;
  return connection;
}

void TokenFromEnvironment(Connection* connection) {
  if (!connection->token.empty()) return;
  if (const char* env = std::getenv("EXOMAP_TOKEN"); env && *env) connection->token = env;
}

core::Status CheckConnection(const Connection& c) {
  if (c.tls_cert.empty() != c.tls_key.empty()) {
    return core::InvalidArgument("--tls-cert and --tls-key must be given together");
  }
  for (const auto& [flag, path] : std::vector<std::pair<std::string, std::string>>{
           {"--tls-ca", c.tls_ca}, {"--tls-cert", c.tls_cert}, {"--tls-key", c.tls_key}}) {
    if (!path.empty() && !core::ReadFileBytes(path).ok())
      return core::InvalidArgument(flag + ": cannot read " + path);
  }
  if (c.token.find_first_of("\r\n") != std::string::npos) {
    return core::InvalidArgument("the token must be one line");
  }
  return core::Status::Ok();
}

std::shared_ptr<grpc::Channel> MakeChannel(const Connection& connection,
                                           int64_t max_message_bytes) {
  grpc::ChannelArguments args;
  args.SetMaxSendMessageSize(static_cast<int>(max_message_bytes));
  args.SetMaxReceiveMessageSize(static_cast<int>(max_message_bytes));
  std::vector<std::unique_ptr<grpc::experimental::ClientInterceptorFactoryInterface>> interceptors;
  if (!connection.token.empty()) {
    interceptors.push_back(std::make_unique<BearerTokenFactory>(connection.token));
  }
  return grpc::experimental::CreateCustomChannelWithInterceptors(
      connection.address, Credentials(connection), args, std::move(interceptors));
}

}  // namespace exomap::client
