#include "tests/integration/map_truth.h"

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "client/bundle/bundle.h"
#include "core/io/tum.h"

namespace exomap::testing {
namespace {

Eigen::Isometry3d Align(const std::vector<Eigen::Vector3d>& from,
                        const std::vector<Eigen::Vector3d>& to) {
  Eigen::Matrix3Xd a(3, from.size()), b(3, to.size());
  for (size_t i = 0; i < from.size(); ++i) {
    a.col(i) = from[i];
    b.col(i) = to[i];
  }
  Eigen::Isometry3d T;
  T.matrix() = Eigen::umeyama(a, b, false);
  return T;
}

}  // namespace

core::StatusOr<std::vector<SimulatedWalk>> ReadSimulatedWalks(const std::filesystem::path& dir) {
  std::ifstream in(dir / "scenario.json");
  if (!in) return core::NotFound((dir / "scenario.json").string() + ": cannot open");
  const nlohmann::json scenario = nlohmann::json::parse(in, nullptr, false);
  if (scenario.is_discarded() || !scenario.contains("sessions")) {
    return core::InvalidArgument((dir / "scenario.json").string() + ": not a scenario");
  }
  std::vector<SimulatedWalk> walks;
  for (const auto& session : scenario["sessions"]) {
    SimulatedWalk walk;
    walk.dir = dir / session["dir"].get<std::string>();
    auto header = client::ReadBundleHeader(walk.dir);
    if (!header.ok()) return header.status();
    walk.header = std::move(*header);
    auto truth = core::ReadTum(walk.dir / "ground_truth" / "poses.txt");
    if (!truth.ok()) return truth.status();
    if (truth->size() != walk.header.vertices.size()) {
      return core::InvalidArgument(walk.dir.string() + ": ground truth and vertices differ in count");
    }
    for (const core::StampedPose& p : *truth) walk.truth.push_back(p.pose.ToIsometry());
    walks.push_back(std::move(walk));
  }
  return walks;
}

core::StatusOr<MapTruth> MapTruth::Fetch(client::ExomapClient& client,
                                         const std::vector<SimulatedWalk>& walks) {
  MapTruth truth;
  for (const SimulatedWalk& walk : walks) {
    auto trajectory = client.GetTrajectory(walk.header.id);
    if (!trajectory.ok() || trajectory->disconnected) continue;
    std::map<int64_t, Eigen::Isometry3d> merged;
    for (const auto& p : trajectory->poses) merged[p.vertex_id] = p.T_map_base.ToIsometry();
    for (size_t i = 0; i < walk.header.vertices.size(); ++i) {
      const auto it = merged.find(walk.header.vertices[i].id);
      if (it == merged.end()) continue;
      truth.world_.push_back(walk.truth[i]);
      truth.map_.push_back(it->second);
    }
  }
  if (truth.world_.size() < 3) {
    return core::FailedPrecondition("the map holds fewer than 3 vertices of the walks");
  }
  std::vector<Eigen::Vector3d> world, map;
  for (size_t i = 0; i < truth.world_.size(); ++i) {
    world.push_back(truth.world_[i].translation());
    map.push_back(truth.map_[i].translation());
  }
  truth.global_ = Align(world, map);
  return truth;
}

Eigen::Isometry3d MapTruth::LocalTruth(const Eigen::Isometry3d& T_world_base,
                                       double radius) const {
  size_t nearest = world_.size();
  double best = radius;
  for (size_t i = 0; i < world_.size(); ++i) {
    const double d = (world_[i].translation() - T_world_base.translation()).norm();
    if (d <= best) {
      best = d;
      nearest = i;
    }
  }
  if (nearest == world_.size()) return GlobalTruth(T_world_base);
  return map_[nearest] * world_[nearest].inverse() * T_world_base;
}

PoseError ErrorOf(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  const Eigen::Isometry3d d = truth.inverse() * estimate;
  return {d.translation().norm(), Eigen::AngleAxisd(d.rotation()).angle() * 180.0 / M_PI};
}

}  // namespace exomap::testing
