#pragma once
// `exomap localize`: where a keyframe (image files, or a bundle's vertices) is in the map
// (MapService.Localize), printed for people or as JSON.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "client/connection.h"

namespace exomap::client {

// Registers `localize (--color C.png [--depth D.png] --camera session.yaml | --bundle DIR
// --vertex ID [--vertex ID...]) [--json]` on `app`; when parsed, *action runs it against
// *server and returns the exit status (0 LOCALIZED, 1 NOT_LOCALIZED or an error).
void AddLocalizeCommand(CLI::App& app, const Connection* server, std::function<int()>* action);

}  // namespace exomap::client
