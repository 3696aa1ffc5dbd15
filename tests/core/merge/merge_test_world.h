#pragma once
// Shared by the merge tests and benchmark: simulated overlapping sessions of the simulator's
// test world, stored in a temporary SQLite store, with their ground truth.

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "storage/sqlite_store.h"
#include "sim/renderer.h"
#include "sim/session_sim.h"
#include "tests/sim/sim_test_world.h"
#include "sim/walk.h"

namespace exomap::core::merge::testing {

// A temporary store file removed on destruction.
struct TempStore {
  std::filesystem::path path;
  std::unique_ptr<storage::SqliteStore> store;
  ~TempStore() {
    store.reset();
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm"}) {
      std::filesystem::remove(path.string() + suffix, ec);
    }
  }
};

// Opens a fresh store in the temp directory.
inline StatusOr<std::unique_ptr<TempStore>> OpenTempStore(const std::string& name) {
  auto t = std::make_unique<TempStore>();
  t->path = std::filesystem::temp_directory_path() /
            ("exomap_merge_" + name + "_" + std::to_string(::getpid()) + ".db");
  std::filesystem::remove(t->path);
  auto store = storage::SqliteStore::Open(t->path);
  if (!store.ok()) return store.status();
  t->store = std::move(*store);
  return t;
}

// Simulates a walk through the test world's waypoints at width x height and stores it.
inline StatusOr<sim::SessionSimResult> SimulateAndStore(
    const sim::World& world, const sim::Renderer& renderer,
    const std::vector<Eigen::Vector2d>& waypoints, uint64_t seed, const std::string& name,
    SessionStore* store, const sim::OdometryNoiseOptions& odometry = {}, int width = 320,
    int height = 240) {
  sim::WalkSpec walk;
  walk.waypoints = waypoints;
  auto base = sim::MakeBaseTrajectory(world, walk, sim::PlanOptions{}, sim::GaitOptions{});
  if (!base.ok()) return base.status();
  sim::SessionSimOptions options;
  options.camera = sim::DefaultThighCamera(width, height);
  options.seed = seed;
  options.name = name;
  options.odometry = odometry;
  auto result = sim::SimulateSession(renderer, world, *base, options);
  if (!result.ok()) return result.status();
  auto put = store->PutSession(result->session, "digest-" + name);
  if (!put.ok()) return put.status();
  result->session.keyframes.clear();  // the store has them; keep the test's memory small
  return result;
}

// Simulates a walk with the given session options (camera, seed, name, odometry, loops
// as set there) and stores it.
inline StatusOr<sim::SessionSimResult> SimulateAndStoreWith(
    const sim::World& world, const sim::Renderer& renderer, const sim::WalkSpec& walk,
    const sim::SessionSimOptions& options, SessionStore* store) {
  auto base = sim::MakeBaseTrajectory(world, walk, sim::PlanOptions{}, sim::GaitOptions{});
  if (!base.ok()) return base.status();
  auto result = sim::SimulateSession(renderer, world, *base, options);
  if (!result.ok()) return result.status();
  auto put = store->PutSession(result->session, "digest-" + options.name);
  if (!put.ok()) return put.status();
  result->session.keyframes.clear();  // the store has them; keep the test's memory small
  return result;
}

// The i-th of an endless family of overlapping walks through the test world's lab (4 to 6
// waypoints among places all walks share), the same for the same i.
inline std::vector<Eigen::Vector2d> LabWalk(int i) {
  static const std::vector<Eigen::Vector2d> places = {
      {1.0, 1.0}, {3.6, 1.8}, {5.3, 2.0}, {5.0, 4.2}, {1.5, 4.2},
      {1.0, 2.0}, {2.0, 4.0}, {5.2, 1.2}, {3.0, 4.3}, {1.2, 3.0}};
  uint64_t state = 0x9E3779B97F4A7C15ull * (i + 1);
  auto next = [&state](int n) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<int>((state >> 33) % n);
  };
  std::vector<Eigen::Vector2d> walk;
  const int count = 4 + next(3);
  int last = -1;
  while (static_cast<int>(walk.size()) < count) {
    const int k = next(static_cast<int>(places.size()));
    if (k == last) continue;
    // Skip a leg shorter than 1.5 m (it adds few keyframes and little overlap).
    if (last >= 0 && (places[k] - places[last]).norm() < 1.5) continue;
    walk.push_back(places[k]);
    last = k;
  }
  return walk;
}

// The true map-frame poses of a simulated session's vertices, in the frame of `map_session`
// (the first merged session): map_T_base = world_T_map⁻¹ · world_T_base.
inline std::vector<Eigen::Vector3d> TruePositionsIn(const sim::SessionSimResult& map_session,
                                                    const sim::SessionSimResult& session) {
  std::vector<Eigen::Vector3d> out;
  for (const sim::StampedPose& g : session.ground_truth) {
    out.push_back((map_session.world_T_map.inverse() * g.pose.ToIsometry()).translation());
  }
  return out;
}

}  // namespace exomap::core::merge::testing
