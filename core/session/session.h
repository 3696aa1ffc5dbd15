#pragma once
// The session model: what one walk of the exoskeleton produces
// (docs/architecture.md, "Data model").
// Plain data, shared by the bundle reader, the store and the server.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace exomap::core {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// A rigid transform: rotation (unit quaternion) then translation.
struct Pose {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();

  Eigen::Isometry3d ToIsometry() const;
  static Pose FromIsometry(const Eigen::Isometry3d& iso);
  bool operator==(const Pose& other) const;
};

// Pinhole RGB-D camera and its mounting on the base frame.
struct CameraCalibration {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double depth_scale = 1000.0;  // depth image units per metre
  Pose T_base_camera;           // camera frame expressed in the base frame
  double stereo_baseline = 0;   // metres between left and right camera; 0 = no stereo
  bool operator==(const CameraCalibration& other) const = default;
};

// One pose-graph vertex: the base frame's pose in the session's map frame at a time.
struct Vertex {
  int64_t id = 0;
  double timestamp = 0;  // seconds
  Pose T_m_b;
  std::string label;  // place label, e.g. "corridor"; empty when unknown
  bool operator==(const Vertex& other) const = default;
};

enum class EdgeKind { kOdometry, kLoop, kInterSession };

// Returns "odometry", "loop" or "inter_session".
const char* EdgeKindName(EdgeKind kind);

// A relative-pose constraint T_from_to with a 6x6 information matrix ordered
// (x, y, z, rx, ry, rz), as in g2o's EDGE_SE3:QUAT.
struct Edge {
  int64_t from = 0;
  int64_t to = 0;
  Pose T_from_to;
  Matrix6d information = Matrix6d::Identity();
  EdgeKind kind = EdgeKind::kOdometry;
  bool operator==(const Edge& other) const = default;
};

// Everything about a session except the heavy per-keyframe data.
struct SessionHeader {
  std::string id;  // UUID chosen by the uploader
  std::string name;
  std::string device;
  int64_t started_at_ms = 0;  // Unix time, milliseconds
  CameraCalibration camera;
  std::vector<Vertex> vertices;
  std::vector<Edge> edges;
  bool operator==(const SessionHeader& other) const = default;
};

// The heavy data attached to one vertex. Images stay encoded as uploaded.
struct Keyframe {
  int64_t vertex_id = 0;
  std::string color_png;  // 8-bit colour (or grey) PNG
  std::string depth_png;  // 16-bit single-channel PNG, units of 1/depth_scale metres
  std::string right_png;  // optional right stereo image; empty when absent
  std::vector<Eigen::Vector3f> cloud;  // point-cloud submap in the base frame, metres
  bool operator==(const Keyframe& other) const = default;
};

// A whole session as uploaded.
struct Session {
  SessionHeader header;
  std::vector<Keyframe> keyframes;
};

// Lifecycle of a stored session (docs/architecture.md, "Data model").
enum class SessionState { kReceived, kMerging, kMerged, kRejected, kRolledBack, kDisconnected };

// Returns "received", "merging", "merged", "rejected", "rolled_back" or "disconnected".
const char* SessionStateName(SessionState state);
// Parses a name from SessionStateName; returns false when unknown.
bool ParseSessionState(const std::string& name, SessionState* state);

}  // namespace exomap::core
