#pragma once
// How `exomap` reports failures: always ONE line on stderr. Errors of a command are
// "exomap: <code>: <message>" with exit status 1; usage errors say what to type instead and
// exit with 2.

#include <CLI/CLI.hpp>
#include <string>

#include "core/common/status.h"

namespace exomap::client {

// Remembers the exomapd address that an unreachable-server error names. main() calls it once
// the command line is parsed.
void SetServerAddressForErrors(const std::string& address);

// The one line printed for `status` (without "exomap: "). An UNAVAILABLE status from the
// transport (not the daemon's own "exomapd is shutting down") becomes a hint naming the
// address and how to start exomapd, instead of gRPC's "failed to connect to all addresses".
std::string ErrorLine(const core::Status& status);

// Prints "exomap: " + ErrorLine(status) on stderr; returns the exit status 1. Control bytes
// are written as \xHH and a line longer than about 1 KiB loses its middle, so what a user
// typed or a file is named cannot break the line or the terminal (also for UsageError).
int Fail(const core::Status& status);

// Prints a usage error as one line on stderr, "exomap: <message>"; returns the exit status 2.
int UsageError(const std::string& message);

// Handles a CLI11 parse error of `app`: --help and --version print to stdout and return 0;
// any other error becomes one line on stderr (see UsageError) naming the subcommand's
// --help, and returns 2.
int ExitOnParseError(CLI::App& app, const CLI::ParseError& e);

}  // namespace exomap::client
