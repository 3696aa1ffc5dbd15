#pragma once
// The importers: each reads one kind of recording and returns a validated session
// (docs/recordings.md). Write it with client::WriteBundle, or stream its keyframes into a
// client::BundleWriter as they are built (ImportOptions::keyframe_sink) and finish the
// bundle with the returned header.

#include <filesystem>
#include <string>

#include "core/common/status.h"
#include "core/session/session.h"
#include "import/import_options.h"

namespace exomap::import {

// Which topics of a ROS 2 bag to read; empty fields are picked by message type.
struct Rosbag2Options {
  std::string color_topic;        // sensor_msgs/msg/Image, 8-bit colour or grey
  std::string depth_topic;        // sensor_msgs/msg/Image, 16UC1 / mono16 mm or 32FC1 m
  std::string right_topic;        // sensor_msgs/msg/Image, right stereo image (no depth topic)
  std::string camera_info_topic;  // sensor_msgs/msg/CameraInfo of the colour camera
  std::string right_camera_info_topic;
  std::string odom_topic;  // nav_msgs/msg/Odometry
  std::string odom_frame;  // with base_frame: take T_odom_base from /tf instead
  std::string base_frame;
  std::string imu_topic;         // sensor_msgs/msg/Imu, for the gravity check
  double sync_tolerance = 0.02;  // seconds between a colour image and its depth / right
};

core::StatusOr<core::Session> ImportRosbag2(const std::filesystem::path& bag,
                                            const Rosbag2Options& topics,
                                            const ImportOptions& options);

// A TUM RGB-D dataset folder: rgb.txt and depth.txt ("t path" lines), images relative to
// the folder, and a TUM trajectory of the colour camera (ground truth or a SLAM estimate).
// Depth PNGs are in units of 1/depth_scale metres (5000 in the TUM benchmark).
struct TumRgbdOptions {
  std::string trajectory;
  double fx = 525.0, fy = 525.0, cx = 319.5, cy = 239.5;  // the benchmark's default camera
  double depth_scale = 5000.0;
  double max_time_difference = 0.02;  // seconds, colour to depth and to trajectory
};
core::StatusOr<core::Session> ImportTumRgbd(const std::filesystem::path& dir,
                                            const TumRgbdOptions& tum,
                                            const ImportOptions& options);

// A EuRoC ASL folder: mav0/cam0 and mav0/cam1 (data.csv or data/<ns>.png, sensor.yaml with
// intrinsics, radtan distortion and T_BS) and a TUM trajectory of the body (IMU) frame.
// Depth comes from SGBM on the rectified pair; the colour image is the rectified left.
struct EurocOptions {
  std::string trajectory;
  double max_time_difference = 0.02;  // seconds, image to trajectory
};
core::StatusOr<core::Session> ImportEuroc(const std::filesystem::path& dir,
                                          const EurocOptions& euroc, const ImportOptions& options);

// Any SLAM's keyframes: a TUM trajectory (ORB-SLAM3's KeyFrameTrajectory.txt, VINS, Kimera)
// of the camera, images in a folder, optional depth in another, and the camera of a bundle's
// session.yaml (intrinsics, depth_scale, T_base_camera). Images are matched to poses by
// the timestamp in their file name (seconds or nanoseconds), else by sorted order.
struct FramesOptions {
  std::string images;
  std::string depth;
  std::string trajectory;
  std::string camera_yaml;
  bool trajectory_of_base = false;  // the trajectory is of the base frame, not the camera
  double max_time_difference = 0.02;
};
core::StatusOr<core::Session> ImportFrames(const FramesOptions& frames,
                                           const ImportOptions& options);

}  // namespace exomap::import
