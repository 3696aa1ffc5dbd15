#pragma once
// From the images a camera recorded to the images of a session's pinhole camera: RGB-D
// images undistorted (depth with nearest-neighbour sampling), or a stereo pair rectified
// with depth from SGBM (core/registration/stereo_depth.h).

#include <opencv2/core.hpp>

#include "core/common/status.h"
#include "core/registration/stereo_depth.h"
#include "core/session/session.h"

namespace exomap::import {

class FrameRectifier {
 public:
  // An RGB-D camera: K (row-major 3x3), distortion (plumb_bob / radtan k1 k2 p1 p2 [k3 ...],
  // empty or all zero = none) and the camera's pose in the base frame.
  static core::StatusOr<FrameRectifier> ForRgbd(int width, int height, const double* K,
                                                const std::vector<double>& distortion,
                                                const Eigen::Isometry3d& T_base_camera);
  // A stereo rig; the session's camera becomes the rectified left camera.
  static core::StatusOr<FrameRectifier> ForStereo(
      const core::registration::StereoCalibration& rig,
      const core::registration::StereoDepthOptions& options);

  // The session's camera (depth_scale left to the builder).
  const core::CameraCalibration& camera() const { return camera_; }
  bool stereo() const { return stereo_; }

  // RGB-D: undistorts colour (8-bit) and depth (CV_32F metres). Stereo: `second` is the raw
  // right image; returns the rectified left as colour, SGBM depth and the rectified right.
  core::Status Apply(const cv::Mat& color, const cv::Mat& second, cv::Mat* out_color,
                     cv::Mat* out_depth, cv::Mat* out_right) const;

 private:
  core::CameraCalibration camera_;
  bool stereo_ = false;
  bool undistort_ = false;
  cv::Mat map_x_, map_y_;
  core::registration::StereoRectification rect_;
  core::registration::StereoDepthOptions sgbm_;
};

}  // namespace exomap::import
