#pragma once
// The ROS 2 messages the importer reads, decoded from CDR (import/cdr_reader.h). Field
// layouts follow the .msg definitions of sensor_msgs, nav_msgs, geometry_msgs, std_msgs and
// tf2_msgs; each decoder refuses a payload too short for its fields or with a bad length.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/status.h"

namespace exomap::import {

// The ROS 2 type names the importer understands.
inline constexpr char kImageType[] = "sensor_msgs/msg/Image";
inline constexpr char kCameraInfoType[] = "sensor_msgs/msg/CameraInfo";
inline constexpr char kOdometryType[] = "nav_msgs/msg/Odometry";
inline constexpr char kTfType[] = "tf2_msgs/msg/TFMessage";
inline constexpr char kImuType[] = "sensor_msgs/msg/Imu";

// std_msgs/Header: builtin_interfaces/Time stamp, string frame_id.
struct RosHeader {
  int32_t sec = 0;
  uint32_t nanosec = 0;
  std::string frame_id;
  int64_t StampNs() const { return int64_t{sec} * 1000000000 + nanosec; }
};

// sensor_msgs/Image.
struct RosImage {
  RosHeader header;
  uint32_t height = 0, width = 0;
  std::string encoding;  // mono8, rgb8, bgr8, mono16, 16UC1, 32FC1, ...
  bool is_bigendian = false;
  uint32_t step = 0;  // bytes per row
  std::string data;
};

// sensor_msgs/CameraInfo (binning and region of interest are decoded and dropped).
struct RosCameraInfo {
  RosHeader header;
  uint32_t height = 0, width = 0;
  std::string distortion_model;  // plumb_bob, rational_polynomial, equidistant, ...
  std::vector<double> d;
  std::array<double, 9> k{};   // row-major 3x3 intrinsics
  std::array<double, 9> r{};   // rectification rotation
  std::array<double, 12> p{};  // 3x4 projection
};

// A rigid transform as geometry_msgs/Pose or Transform carries it.
struct RosTransform {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Isometry3d ToIsometry() const;
};

// nav_msgs/Odometry: the child frame's pose in header.frame_id, with its covariance
// (row-major 6x6, x y z rotX rotY rotZ). The twist is decoded and dropped.
struct RosOdometry {
  RosHeader header;
  std::string child_frame_id;
  RosTransform pose;
  std::array<double, 36> pose_covariance{};
};

// geometry_msgs/TransformStamped: child_frame_id's pose in header.frame_id.
struct RosTransformStamped {
  RosHeader header;
  std::string child_frame_id;
  RosTransform transform;
};

// tf2_msgs/TFMessage.
struct RosTfMessage {
  std::vector<RosTransformStamped> transforms;
};

// sensor_msgs/Imu (covariances dropped).
struct RosImu {
  RosHeader header;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();  // specific force, m/s^2
};

// Each decoder parses a whole CDR payload; errors say which field failed and why.
core::StatusOr<RosImage> DecodeImage(const std::string& cdr);
core::StatusOr<RosCameraInfo> DecodeCameraInfo(const std::string& cdr);
core::StatusOr<RosOdometry> DecodeOdometry(const std::string& cdr);
core::StatusOr<RosTfMessage> DecodeTfMessage(const std::string& cdr);
core::StatusOr<RosImu> DecodeImu(const std::string& cdr);
// Decodes only the std_msgs/Header that starts Image, CameraInfo, Odometry and Imu.
core::StatusOr<RosHeader> DecodeLeadingHeader(const std::string& cdr);

}  // namespace exomap::import
