#include "import/keyframe_selection.h"

#include <cmath>

namespace exomap::import {

double RotationDeg(const Eigen::Isometry3d& T) {
  return Eigen::AngleAxisd(T.rotation()).angle() * 180.0 / M_PI;
}

bool KeyframeSelector::Offer(double t, const Eigen::Isometry3d& T_m_b) {
  bool take = !last_t_.has_value();
  if (!take) {
    const Eigen::Isometry3d step = last_pose_.inverse() * T_m_b;
    take = step.translation().norm() >= options_.distance ||
           RotationDeg(step) >= options_.rotation_deg || t - *last_t_ >= options_.interval;
  }
  if (take) {
    last_t_ = t;
    last_pose_ = T_m_b;
  }
  return take;
}

}  // namespace exomap::import
