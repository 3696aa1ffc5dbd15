#pragma once
// The map-version subcommands of `exomap`: `versions list`, `rollback --to N`,
// `changes VERSION --out DIR`, `sessions remerge ID`, `vocabulary retrain`, and
// `export octomap FILE` / `export cloud FILE`.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "client/connection.h"

namespace exomap::client {

// Registers the commands on `app` (and `sessions remerge` on `sessions`, the two exports
// on `export_command`); when one is parsed, *action runs it against *server and returns
// the exit status.
void AddVersionCommands(CLI::App& app, CLI::App& sessions, CLI::App& export_command,
                        const Connection* server, std::function<int()>* action);

}  // namespace exomap::client
