#pragma once
// Turns keyframes (pose, images, optional odometry covariance) into a core::Session: PNGs,
// a voxel-downsampled cloud in the base frame, odometry edges with their information,
// labels from time ranges, and the gravity check (import/gravity.h).

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/session/session.h"
#include "import/gravity.h"
#include "import/import_options.h"

namespace exomap::import {

// One keyframe as a source hands it over. Images are undistorted (or rectified) for the
// session's pinhole camera.
struct KeyframeInput {
  double timestamp = 0;  // seconds
  Eigen::Isometry3d T_m_b = Eigen::Isometry3d::Identity();
  std::optional<core::Matrix6d> pose_covariance;  // of T_m_b, in the map frame (x y z rx ry rz)
  cv::Mat color;                                  // 8-bit grey or BGR
  cv::Mat depth;                                  // CV_32F metres, 0 = unknown, color's size
  cv::Mat right;                                  // optional 8-bit rectified right image
};

// Back-projects every stride-th pixel with depth in [min_depth, max_depth] into the base
// frame and keeps one centroid per voxel, sorted by voxel (deterministic).
std::vector<Eigen::Vector3f> CloudFromDepth(const cv::Mat& depth_m,
                                            const core::CameraCalibration& camera,
                                            const CloudOptions& options);

// The information of an odometry step T_from_to: from the two absolute covariances when both
// are given and their difference (in the `from` frame) is positive definite, else the
// documented default (import_options.h, OdometryNoise). *from_covariance tells which.
core::Matrix6d StepInformation(const Eigen::Isometry3d& T_m_from, const Eigen::Isometry3d& T_m_to,
                               const std::optional<core::Matrix6d>& cov_from,
                               const std::optional<core::Matrix6d>& cov_to,
                               const OdometryNoise& noise, bool* from_covariance);

// A UUID (version 4 layout) derived from text, so that importing the same recording the same
// way gives the same session id (uploads are idempotent).
std::string UuidFromText(const std::string& text);

class SessionBuilder {
 public:
  // `device` names the source ("rosbag2 /camera/color/image_raw"); `id_text` (the source)
  // and the options that shape the bundle seed the id.
  SessionBuilder(const ImportOptions& options, const core::CameraCalibration& camera,
                 std::string device, std::string id_text);

  // Encodes the images (depth as 16-bit millimetres) and the cloud, validates the keyframe
  // as the server would, and hands it to options.keyframe_sink (kept in the session when
  // there is none); keyframes must come in increasing time.
  core::Status Add(const KeyframeInput& input);
  // An IMU specific-force sample rotated into the map frame (for the gravity check).
  void AddImuSample(const Eigen::Vector3d& specific_force_m) { imu_.push_back(specific_force_m); }
  int keyframes() const { return static_cast<int>(session_.header.vertices.size()); }

  // Labels, edges and the gravity check: refuses (FailedPrecondition, naming the tilt in
  // degrees) a frame tilted more than max_tilt_deg unless options.gravity.align, which
  // rotates every pose so that up is +z. The header is then validated as the server would.
  // The session holds the keyframes unless they went to options.keyframe_sink.
  core::StatusOr<core::Session> Finish();

 private:
  core::Status CheckGravity();
  void Log(const std::string& line) const {
    if (options_.log) options_.log(line);
  }

  ImportOptions options_;
  core::Session session_;
  std::vector<std::optional<core::Matrix6d>> covariances_;
  std::vector<Eigen::Vector3d> imu_;
  std::vector<Eigen::Vector3d> floor_sample_;  // cloud points in the map frame
};

}  // namespace exomap::import
