#pragma once
// Walks: a waypoint walk becomes a smooth, collision-free human path (grid A* on the floor
// map inflated by the body radius, shortcutting, corner rounding) walked at constant speed
// with a thigh-mounted camera's gait; a given TUM trajectory is followed as given.
//
// Walk file (YAML), waypoint form:
//   waypoints: [[x, y], ...]     # world metres, visited in order
//   speed: 1.0                   # m/s
//   start_time: 0.0              # seconds of the first pose
// or trajectory form:
//   trajectory: traj.txt         # TUM file, relative to the walk file; the base frame
//   transform: {translation: [x, y, z], yaw_deg: 0}   # world_T_trajectory
//   estimate: est.txt            # optional TUM file: a real drifting estimate of the same
//                                # walk whose relative motions become the odometry edges
// Either form may set keyframe_distance (m) and keyframe_angle_deg.

#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "sim/trajectory.h"
#include "sim/world.h"

namespace exomap::sim {

// A walk as read from its file.
struct WalkSpec {
  std::vector<Eigen::Vector2d> waypoints;  // waypoint form
  double speed = 1.0;
  double start_time = 0.0;
  std::filesystem::path trajectory;  // trajectory form (absolute after loading)
  Eigen::Isometry3d world_T_trajectory = Eigen::Isometry3d::Identity();
  std::filesystem::path estimate;            // optional real odometry (absolute after loading)
  std::optional<double> keyframe_distance;   // overrides the session options when set
  std::optional<double> keyframe_angle_deg;  // overrides the session options when set
};

// Reads a walk file; errors name the file and the field.
core::StatusOr<WalkSpec> LoadWalkYaml(const std::filesystem::path& path);

// The thigh-mounted camera's gait (applied to waypoint walks only).
struct GaitOptions {
  double hip_height = 0.9;            // metres above the ground of the base (hip) frame
  double stride_hz = 1.0;             // strides per second
  double pitch_amplitude_deg = 15.0;  // thigh swing about the base y axis (30 deg peak to peak)
  double pitch_mean_deg = 0.0;
  double roll_amplitude_deg = 5.0;
  double yaw_amplitude_deg = 3.0;
  double bob_amplitude = 0.025;  // metres, twice per stride
  double sway_amplitude = 0.02;  // metres sideways, once per stride
};

// Path planning options.
struct PlanOptions {
  double cell = 0.05;        // grid resolution, metres
  double inflation = 0.3;    // body radius kept free of walls and furniture
  double sample_hz = 100.0;  // trajectory sampling rate
};

// A planar path through the waypoints, collision free on the inflated floor map.
// Fails, naming the waypoint, when a waypoint is blocked or unreachable.
core::StatusOr<std::vector<Eigen::Vector2d>> PlanPath(const World& world,
                                                      const std::vector<Eigen::Vector2d>& waypoints,
                                                      const PlanOptions& options);

// The true base-frame trajectory in the world frame: for waypoints, the planned path at
// `speed` with the gait; for a given trajectory, its poses mapped by world_T_trajectory.
core::StatusOr<Trajectory> MakeBaseTrajectory(const World& world, const WalkSpec& walk,
                                              const PlanOptions& plan, const GaitOptions& gait);

// Heading (yaw of the base x axis projected on the floor), radians.
double Heading(const core::Pose& pose);

}  // namespace exomap::sim
