// `exomap export elevation DIR`: the merged elevation map as Nav2 / map_server files
// (traversability.pgm + .yaml) and a PNG of elevation and traversability with the merged
// sessions' trajectories.

#include <filesystem>
#include <iostream>
#include <memory>

#include "client/cli/cli_checks.h"
#include "client/cli/cli_errors.h"
#include "client/cli/navigation_commands.h"
#include "client/exomap_client.h"
#include "client/navigation_client.h"
#include "core/terrain/terrain_export.h"

namespace exomap::client {
namespace {

struct ExportElevationArgs {
  std::string dir;
  int64_t version = 0;
  double threshold = 0.5;
};

// The x-y trajectories of the sessions linked to the map frame (disconnected ones have
// poses in a frame of their own and are left out).
core::StatusOr<std::vector<std::vector<Eigen::Vector2d>>> MergedTrajectories(ExomapClient& client) {
  core::StatusOr<std::vector<core::SessionSummary>> sessions = client.ListSessions();
  if (!sessions.ok()) return sessions.status();
  std::vector<std::vector<Eigen::Vector2d>> trajectories;
  for (const core::SessionSummary& s : *sessions) {
    if (s.state != core::SessionState::kMerged) continue;
    core::StatusOr<Trajectory> trajectory = client.GetTrajectory(s.id);
    if (!trajectory.ok()) return trajectory.status();
    if (trajectory->disconnected) continue;
    std::vector<Eigen::Vector2d> xy;
    for (const TrajectoryPose& p : trajectory->poses) xy.push_back(p.T_map_base.translation.head<2>());
    trajectories.push_back(std::move(xy));
  }
  return trajectories;
}

int RunExportElevation(const ExportElevationArgs& args, const Connection& server) {
  ExomapClient client(server);
  NavigationClient navigation(client.channel());
  core::StatusOr<ElevationResult> terrain = navigation.GetElevationMap(std::nullopt, args.version);
  if (!terrain.ok()) return Fail(terrain.status());
  auto trajectories = MergedTrajectories(client);
  if (!trajectories.ok()) return Fail(trajectories.status());
  core::Status nav2 =
      core::terrain::WriteNav2Map(terrain->map, args.dir, "traversability", args.threshold);
  if (!nav2.ok()) return Fail(nav2);
  const std::string png = (std::filesystem::path(args.dir) / "terrain.png").string();
  core::Status drawn = core::terrain::WriteTerrainPng(terrain->map, *trajectories, {}, png);
  if (!drawn.ok()) return Fail(drawn);
  const core::terrain::GridGeometry& g = terrain->map.grid;
  std::cout << "wrote map version " << terrain->version << " (" << g.width << " x " << g.height
            << " cells of " << g.resolution << " m, " << trajectories->size()
            << " trajectories) to " << args.dir
            << ": traversability.pgm, traversability.yaml, terrain.png\n";
  return 0;
}

}  // namespace

void AddExportElevationCommand(CLI::App& export_command, const Connection* server,
                               std::function<int()>* action) {
  auto args = std::make_shared<ExportElevationArgs>();
  auto* cmd = export_command.add_subcommand(
      "elevation", "The elevation map as Nav2 map files (PGM + YAML) and a PNG");
  cmd->add_option("DIR", args->dir, "output directory (created)")->required();
  cmd->add_option("--version", args->version, "map version (0: head)")
      ->check(VersionNumber("the head"));
  cmd->add_option("--threshold", args->threshold,
                  "traversability at or above which a cell is free in the PGM")
      ->check(NumberIn(0.0, 1.0))
      ->capture_default_str();
  cmd->callback([args, server, action] {
    *action = [args, server] { return RunExportElevation(*args, *server); };
  });
}

}  // namespace exomap::client
