#pragma once
// The flags that say how to reach exomapd, shared by `exomap` and the example programs:
// --server, --tls-ca, --tls-cert, --tls-key, --token (env EXOMAP_SERVER, EXOMAP_TOKEN).

#include <CLI/CLI.hpp>
#include <cstdlib>

#include "client/connection.h"

namespace exomap::client {

// Adds the connection flags to `app`; the address default is $EXOMAP_SERVER or
// 127.0.0.1:50051. Call FinishConnectionFlags after parsing.
inline void AddConnectionFlags(CLI::App& app, Connection* connection) {
  if (const char* env = std::getenv("EXOMAP_SERVER"); env && *env) connection->address = env;
  app.add_option("--server", connection->address, "exomapd address HOST:PORT (env EXOMAP_SERVER)")
      ->capture_default_str();
  app.add_option("--tls-ca", connection->tls_ca,
                 "PEM file of the CA that signed exomapd's certificate; connects with TLS");
  app.add_option("--tls-cert", connection->tls_cert,
                 "PEM client certificate, for an exomapd with tls.client_ca (with --tls-key)");
  app.add_option("--tls-key", connection->tls_key, "PEM private key of --tls-cert");
  app.add_option("--token", connection->token,
                 "bearer token sent on every call (env EXOMAP_TOKEN); prefer the variable, "
                 "command lines are visible to other users");
}

// Takes the token from $EXOMAP_TOKEN when --token was not given and checks the TLS files.
inline core::Status FinishConnectionFlags(Connection* connection) {
  TokenFromEnvironment(connection);
  return CheckConnection(*connection);
}

}  // namespace exomap::client
