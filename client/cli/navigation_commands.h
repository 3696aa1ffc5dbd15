#pragma once
// The navigation subcommands of `exomap`: `plan` (MapService.PlanPath) and
// `export elevation` (GetElevationMap, written as Nav2 map files and a PNG).

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "client/connection.h"

namespace exomap::client {

// Registers `plan --from X,Y (--to X,Y | --to-label LABEL) [--json] [--png FILE]` on `app`;
// when parsed, *action runs it against *server and returns the exit status (1 also when
// there is no path).
void AddPlanCommand(CLI::App& app, const Connection* server, std::function<int()>* action);

// Registers `elevation DIR [--version N] [--threshold T]` on the `export` subcommand.
void AddExportElevationCommand(CLI::App& export_command, const Connection* server,
                               std::function<int()>* action);

}  // namespace exomap::client
