#pragma once
// Choosing keyframes from a stream of poses by travelled distance, rotation and time.

#include <Eigen/Geometry>
#include <optional>

#include "import/import_options.h"

namespace exomap::import {

class KeyframeSelector {
 public:
  explicit KeyframeSelector(const KeyframeOptions& options) : options_(options) {}
  // Returns true when the frame at time t with base pose T_m_b should be a keyframe (and
  // then takes it as the new reference). Distance and rotation are measured against the
  // last keyframe, not summed along the path.
  bool Offer(double t, const Eigen::Isometry3d& T_m_b);

 private:
  KeyframeOptions options_;
  std::optional<double> last_t_;
  Eigen::Isometry3d last_pose_ = Eigen::Isometry3d::Identity();
};

// The rotation angle of a relative transform, in degrees.
double RotationDeg(const Eigen::Isometry3d& T);

}  // namespace exomap::import
