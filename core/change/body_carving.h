#pragma once
// Space the walker's own body passed through is free: a session's octree marks the volume
// its body swept along the trajectory as observed free, so objects that are gone leave no
// remnants where the camera never looked (the top of a removed box the walker later walked
// through), and change detection reports them removed.

#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <vector>

namespace exomap::core::change {

// The swept volume around the base frame's origin: a square of half_width in x-y, from
// `below` under the base to `above` over it (map frame z). Zero half_width disables it.
struct BodyCarving {
  double half_width = 0.2;  // inside the 0.5 x 0.5 m footprint
  double below = 0.6;       // the base (pelvis) is ~1 m up: knees and below are not carved
  double above = 0.8;       // the torso and head
};

// Sets every voxel of `tree` inside the volume swept along `trajectory` (base positions in
// walking order, map frame; segments sampled every half voxel) to the clamped free value.
// Returns how many voxels it set.
size_t CarveWalkedVolume(octomap::OcTree& tree, const std::vector<Eigen::Vector3d>& trajectory,
                         const BodyCarving& carving);

}  // namespace exomap::core::change
