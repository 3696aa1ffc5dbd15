#pragma once
// sensor_msgs/Image payloads as OpenCV images: 8-bit colour or grey for color.png, CV_32F
// metres for depth.

#include <opencv2/core.hpp>

#include "core/common/status.h"
#include "import/ros_messages.h"

namespace exomap::import {

// mono8, mono16 (high byte), rgb8, bgr8, rgba8, bgra8 (8UC1 / 8UC3 as mono8 / bgr8) to 8-bit grey
// or BGR image; other encodings are an "unsupported colour encoding" error.
core::StatusOr<cv::Mat> ColorImage(const RosImage& image);

// 16UC1 / mono16 (millimetres, as ROS drivers publish) and 32FC1 (metres) to CV_32F metres,
// 0 where unknown (0, NaN, infinite).
core::StatusOr<cv::Mat> DepthImage(const RosImage& image);

}  // namespace exomap::import
