#pragma once
// Scenarios: a world plus walks and change files, run as a sequence of sessions.
//
// scenario.yaml (in sim/scenarios/<name>/):
//   world: world.yaml
//   sessions:                  # in upload order
//     - {name: s1, walk: walk1.yaml, day: 1, area: 1}
//     - {name: s2, walk: walk2.yaml, changes: add_obstacle.yaml, day: 1, area: 1}
//   query: {start: [x, y, yaw_deg], goal: [x, y, yaw_deg]}   # optional, world frame
//   options: {width: 640, height: 480, keyframe_distance: 0.3, stereo: false,
//             ground_truth_spacing: 0.01}  # optional
// A session's changes apply to the world as the previous session left it.
//
// Output: DIR/<session name>/ (a bundle with ground_truth/) and DIR/scenario.json:
//   {"scenario": ..., "seed": ..., "sessions": [{"dir", "name", "day", "area", "id",
//    "world_T_map": [tx, ty, tz, qx, qy, qz, qw]}, ...], "query": {"start": [x, y, yaw],
//    "goal": [x, y, yaw]}}  with the query in the FIRST session's map frame, yaw in radians.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "sim/ground_truth.h"
#include "sim/session_sim.h"
#include "sim/walk.h"

namespace exomap::sim {

// One session of a scenario.
struct ScenarioSession {
  std::string name;
  std::filesystem::path walk;     // absolute after loading
  std::filesystem::path changes;  // empty = no changes
  int day = 1;
  int area = 1;
};

// A scenario as read from scenario.yaml.
struct ScenarioSpec {
  std::string name;
  std::filesystem::path world;  // absolute after loading
  std::vector<ScenarioSession> sessions;
  std::optional<Eigen::Vector3d> query_start, query_goal;  // world x, y, yaw (radians)
  int width = 640, height = 480;
  std::optional<double> keyframe_distance;
  bool stereo = false;
  double ground_truth_spacing = 0.01;  // metres between world.ply samples
};

// Reads scenario.yaml from a scenario directory; errors name the file and the field.
core::StatusOr<ScenarioSpec> LoadScenario(const std::filesystem::path& dir);

// What running a scenario produced.
struct ScenarioRunResult {
  std::vector<SessionSimResult> sessions;  // without keyframes (already written)
  std::vector<std::filesystem::path> dirs;
};

// Options of one walk run (the `walk` command and each scenario session).
struct WalkRunOptions {
  SessionSimOptions session;
  PlanOptions plan;
  GaitOptions gait;
  GroundTruthOptions ground_truth;
};

// Simulates one walk in `during` (the world after changes) and writes the bundle and its
// ground truth into `out`. `before` is the world before this walk's changes.
core::StatusOr<SessionSimResult> RunWalk(const World& before, const World& during,
                                         const WalkSpec& walk, const WalkRunOptions& options,
                                         const std::filesystem::path& out);

// Runs every session of a scenario into `out` and writes scenario.json.
core::StatusOr<ScenarioRunResult> RunScenario(const ScenarioSpec& spec, uint64_t seed,
                                              const std::filesystem::path& out);

}  // namespace exomap::sim
