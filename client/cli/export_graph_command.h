#pragma once
// `exomap export graph FILE.g2o`: the head version's multi-session pose graph as g2o text.

#include <CLI/CLI.hpp>
#include <functional>

#include "client/connection.h"

namespace exomap::client {

// Registers `graph FILE` on the `export` subcommand; when parsed, *action writes the file
// (whole or not at all) from *server's head version and returns the exit status.
void AddExportGraphCommand(CLI::App& export_command, const Connection* server,
                           std::function<int()>* action);

}  // namespace exomap::client
