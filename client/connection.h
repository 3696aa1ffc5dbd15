#pragma once
// How a client reaches exomapd: address, TLS files and bearer token. Every client of the
// library makes its channel with MakeChannel, so all of them speak TLS and send the token
// the same way (docs/operations.md, "Security").

#include <grpcpp/grpcpp.h>

#include <cstdint>
#include <memory>
#include <string>

#include "core/common/status.h"

namespace exomap::client {

struct Connection {
  std::string address = "127.0.0.1:50051";  // HOST:PORT
  std::string tls_ca;    // PEM file of the CA that signed the server's certificate: TLS when set
  std::string tls_cert;  // PEM client certificate, for a server with tls.client_ca (with tls_key)
  std::string tls_key;   // its private key
  std::string token;     // sent as "authorization: Bearer TOKEN" on every call when set

  // A connection to `address` with no TLS and no token (the loopback default).
  static Connection To(const std::string& address);
  bool tls() const { return !tls_ca.empty() || !tls_cert.empty(); }
};

// Fills the empty token from $EXOMAP_TOKEN.
void TokenFromEnvironment(Connection* connection);

// Checks that the TLS files can be read and that cert and key come together; MakeChannel
// on a connection that fails this gives a channel whose calls fail UNAVAILABLE.
core::Status CheckConnection(const Connection& connection);

// A channel to the connection's address: TLS when tls_ca or tls_cert is set, the token on
// every call's metadata, messages up to `max_message_bytes` both ways. Lazy: the first
// call reports failures.
std::shared_ptr<grpc::Channel> MakeChannel(const Connection& connection, int64_t max_message_bytes);

}  // namespace exomap::client
