#pragma once
// The first pass over a ROS 2 bag: everything small (odometry, TF, camera info, IMU) and
// the stamps of the image topics, so that the second pass can pick keyframes' images while
// streaming them.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "import/bag_reader.h"
#include "import/importers.h"
#include "import/ros_messages.h"
#include "import/tf_buffer.h"

namespace exomap::import {

struct OdometrySample {
  int64_t stamp_ns = 0;
  RosTransform pose;
  std::optional<core::Matrix6d> covariance;  // absent when the message's is all zeros
};

struct BagScan {
  std::vector<int64_t> color_stamps, depth_stamps, right_stamps;  // by message index
  std::string color_frame, right_frame;
  std::vector<OdometrySample> odometry;  // increasing stamps
  std::string odometry_frame, odometry_child;
  TfBuffer tf;
  std::optional<RosCameraInfo> info, right_info;
  std::vector<std::pair<int64_t, Eigen::Vector3d>> imu;  // stamp, specific force (IMU frame)
  std::string imu_frame;
};

// Reads the bag once. Errors name the file, topic and message index (an undecodable
// message, odometry stamps that go back).
core::StatusOr<BagScan> ScanBag(BagReader& bag, const Rosbag2Options& topics);

// The base pose at t_ns in the odometry frame, from the Odometry topic (interpolated) or
// from /tf (odom_frame -> base_frame); covariance of the nearest Odometry message.
core::StatusOr<OdometrySample> PoseAt(const BagScan& scan, const Rosbag2Options& topics,
                                      int64_t t_ns);

// The base frame's name: --base-frame, else the Odometry messages' child_frame_id.
std::string BaseFrame(const BagScan& scan, const Rosbag2Options& topics);

}  // namespace exomap::import
