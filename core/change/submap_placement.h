#pragma once
// Moving a session's volumetric map without casting its rays again (after Voxgraph and
// maplab 2's dense submaps: a loop closure re-places submaps, it does not re-integrate them).
//
// A session's octree is built once, from its rays at the poses of one map version, and kept
// with those poses. When a later optimisation moves the session, the correction that maps
// the build poses onto the new ones is estimated as one rigid transform; if it explains
// every vertex within a tolerance, the stored octree is resampled through it (one look-up
// per voxel, no ray casting). A session the optimisation bent beyond the tolerance must be
// built again from its rays.

#include <octomap/OcTree.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "core/change/change_detection.h"
#include "core/session/session.h"

namespace exomap::core::change {

// The rigid correction from one set of a session's poses to another.
struct RigidCorrection {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // T_map_new · T_map_built⁻¹
  // The largest disagreement left over any vertex: translation + angle × lever arm.
  double worst_residual = 0;
  bool identity = false;  // every pose is bit-for-bit the same: nothing to resample
};

// The rigid transform T that best maps `built` onto `now` (mean rotation, then mean
// translation of the per-vertex corrections), and the worst vertex's residual with a point
// `lever_arm` metres out. nullopt when the two do not hold the same vertex ids or are empty.
std::optional<RigidCorrection> EstimateRigidCorrection(const std::map<int64_t, Pose>& built,
                                                       const std::map<int64_t, Pose>& now,
                                                       double lever_arm);

// A correction that may bend: the session's vertices, in id order, are cut into pieces of a
// few consecutive vertices, each with its own rigid correction; a voxel moves with the
// piece whose build-time vertex is nearest to it (as a deformation graph along the
// trajectory moves the map around it).
struct PiecewiseCorrection {
  std::vector<Eigen::Isometry3d> transforms;  // one a piece
  std::vector<Eigen::Vector3d> anchors;       // every vertex's position when built
  std::vector<int> piece_of_anchor;           // the piece each anchor belongs to
  double worst_residual = 0;                  // the worst piece's (RigidCorrection)
  bool identity = false;                      // every pose is bit-for-bit the same
};

// Cuts `built` and `now` into pieces of `vertices_per_piece` consecutive vertices (the last
// one takes the remainder when it would be shorter than half a piece) and estimates each
// piece's rigid correction. nullopt as EstimateRigidCorrection.
std::optional<PiecewiseCorrection> EstimatePiecewiseCorrection(const std::map<int64_t, Pose>& built,
                                                               const std::map<int64_t, Pose>& now,
                                                               int vertices_per_piece,
                                                               double lever_arm);

// `source` resampled through the correction: each source leaf moves with the piece nearest
// to its centre, and each voxel of the result takes the value of the leaf that contains
// its centre mapped back by that piece's transform. Where neighbouring pieces disagree, a
// voxel may be claimed by both (the later leaf wins) or by neither (it stays unknown): a
// seam at most as wide as their disagreement. Resolution, sensor model and pruning as
// TransformOctree.
std::unique_ptr<octomap::OcTree> WarpOctree(const octomap::OcTree& source,
                                            const PiecewiseCorrection& correction);

// `source` resampled through T: every finest voxel of the result takes the value of the
// source leaf that contains its centre mapped back by T⁻¹ (nearest-voxel resampling, so
// occupancy moves by at most half a voxel diagonal from where T puts it). Unknown space
// stays unknown. The result has the source's resolution and sensor model, updated inner
// nodes and is pruned. An identity T gives a copy.
std::unique_ptr<octomap::OcTree> TransformOctree(const octomap::OcTree& source,
                                                 const Eigen::Isometry3d& T);

}  // namespace exomap::core::change
