#pragma once
// Where exomap-sim finds its scenarios, and which there are (docs/simulator.md, "Where
// scenarios are found"). No path is compiled in: the scenarios are data installed beside the
// tool, so a copied or installed binary finds its own.

#include <filesystem>
#include <string>
#include <vector>

#include "core/common/status.h"

namespace exomap::sim {

// The folders looked in when --scenarios is not given, in order: `scenarios/` next to the
// executable (the build copies them to build/bin/scenarios), then
// `../share/exomap/scenarios` from it (an installed prefix).
std::vector<std::filesystem::path> DefaultScenarioDirs(const std::filesystem::path& executable);

// The scenarios folder to use: `flag_value` (the --scenarios flag) when not empty, else the
// first of DefaultScenarioDirs that exists. kNotFound names every folder looked in and the
// --scenarios flag.
core::StatusOr<std::filesystem::path> FindScenarioDir(const std::string& flag_value,
                                                      const std::filesystem::path& executable);

// The names of the scenarios in `dir`, sorted: its sub-folders holding a scenario.yaml (or,
// for the EuRoC flights, euroc.yaml). Empty when `dir` cannot be read.
std::vector<std::string> ListScenarios(const std::filesystem::path& dir);

// This process's executable file (/proc/self/exe), or `argv0` made absolute when that cannot
// be read.
std::filesystem::path ExecutablePath(const char* argv0);

}  // namespace exomap::sim
