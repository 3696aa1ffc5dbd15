#pragma once
// How exomap-sim reports usage errors, as `exomap` does: ONE line on stderr,
// "exomap-sim: <what is wrong> (see `exomap-sim <command> --help`)", and exit status 2.

#include <CLI/CLI.hpp>
#include <string>

namespace exomap::sim {

// Prints "exomap-sim: <message>" as one line on stderr; returns the exit status 2.
int UsageError(const std::string& message);

// Handles a CLI11 parse error of `app`: --help and --version print to stdout and return 0;
// any other error becomes one line on stderr naming the command's --help, and returns 2.
int ExitOnParseError(CLI::App& app, const CLI::ParseError& e);

}  // namespace exomap::sim
