#pragma once
// Where "up" is in a session's map frame: from IMU specific force (at rest and on average
// over a walk it points up), or from the dominant floor plane of the keyframe clouds.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace exomap::import {

struct UpEstimate {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  // unit vector in the map frame
  std::string source;                             // "IMU (812 samples)", "floor plane (...)"
  double TiltDeg() const;                         // angle between up and the map's +z
};

// The mean direction of IMU specific-force vectors already rotated into the map frame.
// nullopt when there are none or they cancel out.
std::optional<UpEstimate> UpFromImu(const std::vector<Eigen::Vector3d>& specific_force_m);

// The normal of the largest plane within 45 degrees of `prior_up` (the cameras' mean "up",
// minus their image y axis: cameras are carried upright) that lies below the base positions
// (so a ceiling is not taken for the floor), oriented towards them; found by a seeded
// RANSAC (3 cm threshold) and refined by least squares. nullopt when no such plane holds at
// least 300 points and 3% of the cloud.
std::optional<UpEstimate> UpFromFloor(const std::vector<Eigen::Vector3d>& points_m,
                                      const std::vector<Eigen::Vector3d>& base_positions_m,
                                      const Eigen::Vector3d& prior_up = Eigen::Vector3d::UnitZ());

}  // namespace exomap::import
