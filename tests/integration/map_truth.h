#pragma once
// Ground truth in the map frame, for localization tests and benchmarks: the simulator's walks
// (exomap-sim scenario folders) with their true poses, and a query's true pose in the map
// frame taken relative to the nearest merged map vertex (its merged pose times the true
// relative pose), so that a localization's error is measured against the map around it
// rather than against the map's own drift elsewhere. The global rigid alignment over every
// vertex (which adds the map's own error) is there too.

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "client/exomap_client.h"
#include "core/session/session.h"

namespace exomap::testing {

// One walk of a scenario folder: its bundle header and true poses in vertex order.
struct SimulatedWalk {
  std::filesystem::path dir;
  core::SessionHeader header;
  std::vector<Eigen::Isometry3d> truth;  // T_world_base per vertex
};

// Every walk listed in dir/scenario.json; errors name the file.
core::StatusOr<std::vector<SimulatedWalk>> ReadSimulatedWalks(const std::filesystem::path& dir);

// The merged map vertices of some walks, with their true positions.
class MapTruth {
 public:
  // Fetches the walks' merged trajectories (disconnected sessions left out) from exomapd.
  // FailedPrecondition when fewer than 3 vertices are in the map.
  static core::StatusOr<MapTruth> Fetch(client::ExomapClient& client,
                                        const std::vector<SimulatedWalk>& walks);

  // The true T_map_base of a body at true pose T_world_base: relative to the nearest map
  // vertex within `radius` metres (T_map_v * T_world_v^-1 * T_world_base), else through
  // the global alignment.
  Eigen::Isometry3d LocalTruth(const Eigen::Isometry3d& T_world_base, double radius = 2.0) const;
  // The same through the global alignment (includes the map's own error).
  Eigen::Isometry3d GlobalTruth(const Eigen::Isometry3d& T_world_base) const {
    return global_ * T_world_base;
  }
  size_t size() const { return world_.size(); }

 private:
  std::vector<Eigen::Isometry3d> world_, map_;  // true and merged T_x_base per vertex
  Eigen::Isometry3d global_ = Eigen::Isometry3d::Identity();
};

// Translation (metres) and rotation (degrees) between an estimate and the truth.
struct PoseError {
  double translation = 0;
  double rotation_deg = 0;
  bool Within(double metres, double degrees) const {
    return translation <= metres && rotation_deg <= degrees;
  }
};
PoseError ErrorOf(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth);

}  // namespace exomap::testing
