#pragma once
// `exomap bundle import SOURCE ...`: real recordings (ROS 2 bags, TUM RGB-D, EuRoC, any
// SLAM's keyframes) written as a session bundle (docs/recordings.md).

#include <CLI/CLI.hpp>
#include <functional>

namespace exomap::client {

// Registers `import rosbag2|tum-rgbd|euroc|frames` under the `bundle` subcommand; when one
// is parsed, *action runs it and returns the exit status (1 with "exomap: <error>" on
// stderr when the import or the bundle's validation fails).
void AddBundleImportCommand(CLI::App& bundle_command, std::function<int()>* action);

}  // namespace exomap::client
