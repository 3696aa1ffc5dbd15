#include "import/frame_rectifier.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace exomap::import {

core::StatusOr<FrameRectifier> FrameRectifier::ForRgbd(int width, int height, const double* K,
                                                       const std::vector<double>& distortion,
                                                       const Eigen::Isometry3d& T_base_camera) {
  if (width <= 0 || height <= 0 || !(K[0] > 0) || !(K[4] > 0)) {
    return core::InvalidArgument("camera: size " + std::to_string(width) + "x" +
                                 std::to_string(height) + " and focal lengths " +
                                 std::to_string(K[0]) + ", " + std::to_string(K[4]) +
                                 " are not a usable camera");
  }
  FrameRectifier r;
  r.camera_.width = width;
  r.camera_.height = height;
  r.camera_.fx = K[0];
  r.camera_.fy = K[4];
  r.camera_.cx = K[2];
  r.camera_.cy = K[5];
  r.camera_.T_base_camera = core::Pose::FromIsometry(T_base_camera);
  for (double d : distortion) r.undistort_ = r.undistort_ || d != 0;
  if (r.undistort_) {
    const cv::Matx33d Km(K[0], K[1], K[2], K[3], K[4], K[5], K[6], K[7], K[8]);
    cv::initUndistortRectifyMap(Km, cv::Mat(distortion, true).reshape(1, 1), cv::Mat(), Km,
                                cv::Size(width, height), CV_32FC1, r.map_x_, r.map_y_);
  }
  return r;
}

core::StatusOr<FrameRectifier> FrameRectifier::ForStereo(
    const core::registration::StereoCalibration& rig,
    const core::registration::StereoDepthOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return core::InvalidArgument("stereo depth options: " + error);
  auto rect = core::registration::BuildStereoRectification(rig);
  if (!rect.ok()) return rect.status();
  FrameRectifier r;
  r.stereo_ = true;
  r.rect_ = std::move(*rect);
  r.sgbm_ = options;
  const auto& cam = r.rect_.rectified_left;
  r.camera_.width = rig.width;
  r.camera_.height = rig.height;
  r.camera_.fx = cam.fx;
  r.camera_.fy = cam.fy;
  r.camera_.cx = cam.cx;
  r.camera_.cy = cam.cy;
  r.camera_.T_base_camera = core::Pose::FromIsometry(cam.T_base_camera);
  r.camera_.stereo_baseline = r.rect_.baseline;
  return r;
}

core::Status FrameRectifier::Apply(const cv::Mat& color, const cv::Mat& second, cv::Mat* out_color,
                                   cv::Mat* out_depth, cv::Mat* out_right) const {
  if (color.cols != camera_.width || color.rows != camera_.height ||
      second.size() != color.size()) {
    return core::InvalidArgument("image sizes " + std::to_string(color.cols) + "x" +
                                 std::to_string(color.rows) + " and " +
                                 std::to_string(second.cols) + "x" + std::to_string(second.rows) +
                                 " differ from the camera's " + std::to_string(camera_.width) +
                                 "x" + std::to_string(camera_.height) +
                                 (stereo_ ? "" : " (record depth aligned to the colour image)"));
  }
  if (!stereo_) {
    if (!undistort_) {
      *out_color = color;
      *out_depth = second;
      return core::Status::Ok();
    }
    cv::remap(color, *out_color, map_x_, map_y_, cv::INTER_LINEAR);
    cv::remap(second, *out_depth, map_x_, map_y_, cv::INTER_NEAREST);
    return core::Status::Ok();
  }
  cv::Mat left_grey, right_grey;
  if (color.channels() == 3)
    cv::cvtColor(color, left_grey, cv::COLOR_BGR2GRAY);
  else
    left_grey = color;
  if (second.channels() == 3)
    cv::cvtColor(second, right_grey, cv::COLOR_BGR2GRAY);
  else
    right_grey = second;
  auto depth = core::registration::ComputeStereoDepth(left_grey, right_grey, rect_, sgbm_);
  if (!depth.ok()) return depth.status();
  *out_color = depth->left_rectified;
  *out_depth = depth->depth;
  cv::remap(right_grey, *out_right, rect_.right_map_x, rect_.right_map_y, cv::INTER_LINEAR);
  return core::Status::Ok();
}

}  // namespace exomap::import
