#pragma once
// The `euroc` scenario: the six real EuRoC V1/V2 flights (ground truth from
// <data>/euroc_groundtruth/) flown as six sessions in one furnished Vicon room, V1 on day 1
// and V2 on day 2 with objects moved in between; odometry is the real drifting estimates'
// own relative motion (<data>/euroc_estimates/). Described by euroc.yaml beside this file.

#include <filesystem>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/session/session.h"
#include "sim/scenario.h"
#include "sim/trajectory.h"

namespace exomap::sim {

// One flight of the scenario file.
struct EurocSession {
  std::string name;                  // e.g. "V1_01"; also the bundle directory name
  std::filesystem::path groundtruth;  // relative to the data folder
  std::filesystem::path estimate;     // relative to the data folder
  std::filesystem::path changes;      // absolute; empty = none
  int day = 1;
  int area = 1;
};

// euroc.yaml as read.
struct EurocSpec {
  std::filesystem::path world;  // absolute
  std::vector<EurocSession> sessions;
  int width = 640, height = 480;
  double keyframe_distance = 0.3;
  double keyframe_angle_deg = 15.0;
  int max_keyframes = 150;
};

// How to run it.
struct EurocRunOptions {
  // Holds euroc_groundtruth/ and euroc_estimates/; required (exomap-sim's --data defaults to
  // the real-data folder, EXOMAP_DATA_DIR, see docs/benchmarks.md).
  std::filesystem::path data_dir;
  std::filesystem::path scenario_dir;  // folder of euroc.yaml; required
  uint64_t seed = 1;
  int width = 0, height = 0;      // > 0 overrides the file
  int max_keyframes = 0;          // > 0 overrides the file
  std::vector<std::string> only;  // session names to run (empty = all)
  bool stereo = false;
  GroundTruthOptions ground_truth;
};

// Reads euroc.yaml from `dir`; errors name the file and field.
core::StatusOr<EurocSpec> LoadEurocSpec(const std::filesystem::path& dir);

// Ok when every file the spec needs exists under data_dir; otherwise NotFound with a message
// saying plainly which file is missing and how to point --data at the data.
core::Status CheckEurocData(const EurocSpec& spec, const std::filesystem::path& data_dir);

// The EuRoC VI-sensor's left camera as a pinhole of width x height (fx = fy = 458 px at
// 640 x 480, scaled with the width), mounted on the body (IMU) frame by cam0's real T_BS.
core::CameraCalibration EurocCamera(int width, int height);

// The ground truth cut to the time span the estimate covers (the odometry must exist at
// every vertex); fails when they do not overlap by at least two seconds.
core::StatusOr<Trajectory> CropToEstimate(const Trajectory& groundtruth,
                                          const Trajectory& estimate);

// Session options whose keyframe thresholds (distance and angle, scaled together, never
// below the given ones) keep the vertex count of `base` at most max_keyframes.
SessionSimOptions FitKeyframes(const Trajectory& base, SessionSimOptions options,
                               int max_keyframes);

// Runs the scenario into `out`: one bundle per session plus scenario.json (same layout as
// RunScenario's). Fails with CheckEurocData's message when the data is missing.
core::StatusOr<ScenarioRunResult> RunEurocScenario(const EurocRunOptions& options,
                                                   const std::filesystem::path& out);

}  // namespace exomap::sim
