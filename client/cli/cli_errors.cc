#include "client/cli/cli_errors.h"

#include <iostream>

namespace exomap::client {
namespace {

std::string& ServerAddress() {
  static std::string address = "127.0.0.1:50051";
  return address;
}

// "exomap sessions show": the program and the subcommands the parser had entered.
std::string CommandPath(const CLI::App& app) {
  std::string path = "exomap";
  const CLI::App* at = &app;
  while (true) {
    const auto entered = at->get_subcommands();
    if (entered.empty()) return path;
    at = entered.front();
    path += " " + at->get_name();
  }
}

// CLI11 messages on one line.
std::string OneLine(std::string text) {
  while (!text.empty() && text.back() == '\n') text.pop_back();
  for (size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at)) {
    text.replace(at, 1, "; ");
  }
  return text;
}

}  // namespace

void SetServerAddressForErrors(const std::string& address) { ServerAddress() = address; }

std::string ErrorLine(const core::Status& status) {
  const bool from_daemon = status.message().rfind("exomapd is shutting down", 0) == 0;
  if (status.code() != core::StatusCode::kUnavailable || from_daemon) return status.ToString();
  return std::string(core::StatusCodeName(status.code())) + ": cannot reach exomapd at " + ServerAddress() +
         " (is it running? start it with `exomapd --store FILE`, or pass --server HOST:PORT)";
}

int Fail(const core::Status& status) {
  std::cerr << "exomap: " << ErrorLine(status) << "\n";
  return 1;
}

int UsageError(const std::string& message) {
  std::cerr << "exomap: " << message << "\n";
  return 2;
}

int ExitOnParseError(CLI::App& app, const CLI::ParseError& e) {
  if (e.get_exit_code() == 0) return app.exit(e);  // --help, --help-all, --version
  return UsageError(OneLine(e.what()) + " (see `" + CommandPath(app) + " --help`)");
}

}  // namespace exomap::client
