#pragma once
// The flags that say how to reach exomapd, shared by `exomap` and the example programs:
// --server, --tls-ca, --tls-cert, --tls-key, --token (env EXOMAP_SERVER, EXOMAP_TOKEN).

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <optional>
#include <string>

#include "client/connection.h"
#include "core/common/host_port.h"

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

// The option group the connection flags are listed under in every --help.
inline constexpr const char* kConnectionFlagsGroup = "Connection to exomapd (anywhere on the line)";

// Adds the connection flags to `app` and to every subcommand below it, so that they are
// accepted before or after the subcommand and listed in each subcommand's --help. Call it
// after the last subcommand was added.
inline void AddConnectionFlagsEverywhere(CLI::App& app, Connection* connection) {
  AddConnectionFlags(app, connection);
  for (const char* flag : {"--server", "--tls-ca", "--tls-cert", "--tls-key", "--token"}) {
    app.get_option(flag)->group(kConnectionFlagsGroup);
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App* s) { return !s->get_name().empty(); })) {
    AddConnectionFlagsEverywhere(*sub, connection);
  }
}

// Ok for HOST:PORT with a port 1..65535 (gRPC target URIs such as unix:PATH or
// dns:///HOST:PORT are left to gRPC); otherwise an error that says what to type.
inline core::Status CheckServerAddress(const std::string& address) {
  if (address.rfind("unix", 0) == 0 || address.find(":/") != std::string::npos) {
    return core::Status::Ok();
  }
  const std::optional<int> port = core::PortOf(address);
  if (!port || *port < 1) {
    return core::InvalidArgument("--server takes HOST:PORT with a port 1-65535, e.g. --server "
                                 "127.0.0.1:50051; got '" + address + "'");
  }
  return core::Status::Ok();
}

// Takes the token from $EXOMAP_TOKEN when --token was not given, checks the server address
// (from --server or $EXOMAP_SERVER) and the TLS files.
inline core::Status FinishConnectionFlags(Connection* connection) {
  TokenFromEnvironment(connection);
  EXOMAP_RETURN_IF_ERROR(CheckServerAddress(connection->address));
  return CheckConnection(*connection);
}

}  // namespace exomap::client
