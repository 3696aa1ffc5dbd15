#pragma once
// The camera mount assumed when a source gives the camera's trajectory but no base frame:
// the base sits at the camera with x forward, y left, z up (the optical frame's z, -x, -y).

#include <Eigen/Geometry>

namespace exomap::import {

inline Eigen::Isometry3d OpticalMount() {
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  return T;
}

}  // namespace exomap::import
