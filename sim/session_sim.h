#pragma once
// From a true base trajectory in a world to a session as the exoskeleton's SLAM would
// upload it: keyframes (RGB-D from the thigh camera, submaps), drifting odometry edges,
// intra-session loop edges (a few wrong), place labels, and the ground truth beside it.
//
// Frames: the session's map frame (its SLAM frame) is gravity aligned, with its origin at
// the first vertex's true base position and its x axis along that vertex's heading:
// world_T_map = Translation(p0) * Rz(heading0). T_m_b of vertex 0 is therefore zero in
// x, y, z and yaw (it keeps the thigh's roll and pitch); later vertices drift.
//
// Odometry noise, per edge with true relative motion of length d (metres): a translation
// bias b_t (per-axis N(0, translation_drift) in x, y; a quarter of it in z) and a yaw bias
// b_y (N(0, yaw_drift) rad per metre), both random walks in distance, add b_t d and b_y d;
// white noise adds N(0, translation_white) per axis and N(0, rotation_white) per angle.
// The edge information is diag(1 / sigma^2) of those terms together.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/session/session.h"
#include "sim/renderer.h"
#include "sim/trajectory.h"
#include "sim/walk.h"
#include "sim/world.h"

namespace exomap::sim {

// Drift of the simulated odometry (see the header comment for the model).
struct OdometryNoiseOptions {
  double translation_drift = 0.025;  // bias per metre travelled, per axis (x, y)
  double yaw_drift = 0.003;          // rad per metre travelled
  double bias_walk = 0.005;          // bias change per sqrt(metre)
  double translation_white = 0.004;  // metres per edge, per axis
  double rotation_white = 0.003;     // radians per edge, per axis
};

// Intra-session loop closures.
struct LoopOptions {
  double max_distance = 1.0;        // metres between the two base positions (planar)
  double max_yaw_deg = 30.0;        // heading difference
  double min_time_gap = 10.0;       // seconds between the two vertices
  int min_vertex_gap = 3;           // at most one loop edge every this many vertices
  double translation_sigma = 0.02;  // metres, noise of a correct loop measurement
  double rotation_sigma_deg = 0.5;
  double wrong_fraction = 0.05;  // share of loop edges that join the wrong place
};

// Everything a simulated session depends on besides the world and the trajectory.
struct SessionSimOptions {
  core::CameraCalibration camera;  // DefaultThighCamera() unless set
  DepthNoiseOptions depth;
  OdometryNoiseOptions odometry;
  LoopOptions loops;
  double keyframe_distance = 0.3;      // metres of base motion between vertices
  double keyframe_angle_deg = 15.0;    // heading change between vertices
  double keyframe_max_interval = 2.0;  // seconds: a vertex at least this often
  bool angle_from_heading = true;      // false: full rotation angle (given trajectories)
  double submap_voxel = 0.05;          // metres, voxel grid of the per-vertex cloud
  int submap_pixel_step = 2;           // back-project every n-th pixel in x and y
  bool stereo = false;                 // also render right images
  int max_keyframes = 0;               // > 0: stop after this many vertices
  // A real drifting estimate of the same walk (e.g. a VIO run): when non-empty, odometry
  // edges are its own relative motions between the vertex times instead of simulated drift.
  Trajectory odometry_source;
  uint64_t seed = 1;
  std::string id;  // UUID; DeterministicUuid(name + seed) when empty
  std::string name = "sim walk";
  std::string device = "exomap-sim";
  int64_t started_at_ms = 1767225600000;  // 2026-01-01T00:00:00Z
};

// The thigh camera: 640x480, fx = fy = 525, mounted on the front of the left thigh 0.2 m
// below the hip, looking forward and 5 degrees down (the gait swings it +-15 degrees).
core::CameraCalibration DefaultThighCamera(int width = 640, int height = 480);

// A session with its ground truth and diagnostics.
struct SessionSimResult {
  core::Session session;
  Trajectory ground_truth;  // true base pose in the world at each vertex's timestamp
  Eigen::Isometry3d world_T_map = Eigen::Isometry3d::Identity();
  int loop_edges = 0;  // loop edges written (wrong ones included)
  int wrong_loop_edges = 0;
  double path_length = 0;     // metres, true base path between the first and last vertex
  double render_seconds = 0;  // wall time spent rendering and encoding keyframes
};

// Selects vertices along `base`, renders them in `renderer` (the world as it is during
// this walk), and builds the session. Deterministic for the same inputs and seed.
core::StatusOr<SessionSimResult> SimulateSession(const Renderer& renderer, const World& world,
                                                 const Trajectory& base,
                                                 const SessionSimOptions& options);

// Returns a UUID-formatted string derived from `key` (same key, same UUID).
std::string DeterministicUuid(const std::string& key);

// Returns the indices into `base` chosen as vertices.
std::vector<size_t> SelectKeyframes(const Trajectory& base, const SessionSimOptions& options);

}  // namespace exomap::sim
