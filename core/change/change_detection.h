#pragma once
// Change detection for the lifelong map update (paper Sec. III-B.3, eqs. 2-3, after LiSTA).
//
// Each merged session becomes an OctoMap octree O_c (5 cm) built from its optimised poses
// and submaps, with rays from the camera origin so free space is known. Against the prior
// lifelong octree O_p:
//   removed  O_r = voxels occupied in O_p and observed free in O_c
//   added    O_a = voxels occupied in O_c and observed free in O_p
//   change-free prior  Õ_p = O_p − O_r                       (eq. 2, node deletion)
//   lifelong           O_l = Õ_p + O_c, occupied overwriting free   (eq. 3)
// Only voxels known to both octrees are compared, so a session covering another part of the
// building removes nothing elsewhere. Two filters clean the reported O_r and O_a of noise
// and misalignment: a changed voxel next to an occupied voxel of the other octree is a
// surface that shifted, not a change (ChangeOptions::surface_tolerance_voxels), and change
// blobs (26-connected components of finest voxels) smaller than
// ChangeOptions::min_blob_voxels are dropped. The lifelong update uses every voxel O_c
// observed free (eq. 2 with the unfiltered O_r), so a removed object leaves no remnants in
// O_l.
//
// Following the optimisation (see docs/architecture.md, "Change detection"): a merge may move
// earlier sessions. SessionsMoved says which moved by more than a tolerance (default half a
// voxel at the far end of a ray); the caller rebuilds only those sessions' octrees from
// their new poses (BuildSessionOctree, the expensive ray casting) and calls ReplayLifelong
// from the lifelong octree that preceded the earliest moved session, reusing the kept
// octrees of the sessions that did not move. When nothing moved (the usual case) a merge is
// one BuildSessionOctree + one DetectChanges, whose cost depends on the area the new session
// covers, not on how many sessions the map holds.

#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/status.h"
#include "core/merge/map_state.h"
#include "core/session/session.h"

namespace exomap::core::change {

// How a session's points become an octree.
struct OctreeOptions {
  double resolution = 0.05;  // metres (paper: 5 cm)
  double max_range = 5.0;    // metres; longer rays mark free space up to here, no endpoint
  double prob_hit = 0.7;     // OctoMap's defaults
  double prob_miss = 0.4;
  double clamping_min = 0.1192;
  double clamping_max = 0.971;
  // Returns false (and says why in *why) when an option is out of range.
  bool IsValid(std::string* why) const;
};

// One scan in the map frame: the sensor origin and the points it saw.
struct PlacedScan {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3f> points;
};

// The scan of one keyframe: its base-frame cloud moved by the vertex pose T_map_base, with
// the ray origin at the camera (T_map_base * T_base_camera).
PlacedScan PlaceKeyframeScan(const Pose& T_map_base, const Pose& T_base_camera,
                             const std::vector<Eigen::Vector3f>& cloud_in_base);

// An octree with every scan's rays inserted (discretised, lazy evaluation, then inner nodes
// updated and the tree pruned). Never null; InvalidArgument when the options are invalid.
// The rays are traced on up to `workers` threads (0: every core) and the scans added in
// order, so the tree is the same, byte for byte, for any number of workers.
StatusOr<std::unique_ptr<octomap::OcTree>> BuildSessionOctree(const std::vector<PlacedScan>& scans,
                                                              const OctreeOptions& options,
                                                              int workers = 1);

// How detected changes are filtered.
struct ChangeOptions {
  // Removed or added blobs (26-connected finest voxels) with fewer voxels are dropped.
  // 1 keeps everything.
  int min_blob_voxels = 8;
  // A surface that only shifted is no change: a voxel is reported removed (added) only when
  // the other octree holds no occupied voxel within this many voxels of it. Depth noise and
  // rays grazing a floor or wall otherwise report a layer of changes along every surface.
  // 0 reports every voxel.
  int surface_tolerance_voxels = 1;
  // Evidence thresholds (occupancy probability): a voxel is compared as occupied above
  // min_occupied_probability and as free below max_free_probability; in between (one
  // grazing ray, a voxel hit and missed about equally often) it is no evidence either way.
  double min_occupied_probability = 0.5;
  double max_free_probability = 0.5;
  // Objects go as a whole: the occupied voxels of O_p stacked directly on a removed blob
  // (same x-y, contiguous upwards) that O_c never observed are removed with it. A thigh
  // camera sees a box's lower sides free once it is gone but rarely its top, which would
  // otherwise float in the lifelong map and block the body's column. Only blobs that pass
  // the blob filter carry anything, so a noise voxel at a wall's foot cannot take the wall.
  bool remove_resting_on_removed = true;
};

// Voxel counts are finest voxels (a pruned leaf counts as all the voxels it stands for).
struct ChangeCounts {
  size_t compared_occupied = 0;   // occupied voxels of O_p and O_c that the other one observed
  size_t removed = 0, added = 0;  // after the blob filter
  size_t removed_filtered = 0, added_filtered = 0;  // dropped by the blob filter
  size_t lifelong_occupied = 0;
};

// The outcome of one differencing step. The three trees share the inputs' resolution.
struct ChangeResult {
  std::unique_ptr<octomap::OcTree> removed;   // O_r (occupied voxels only)
  std::unique_ptr<octomap::OcTree> added;     // O_a (occupied voxels only)
  std::unique_ptr<octomap::OcTree> lifelong;  // O_l = (O_p − O_r) + O_c
  ChangeCounts counts;
  double seconds = 0;  // wall-clock time of the step
};

// Differences `current` (O_c) against `prior` (O_p; null for the first session, which
// yields empty O_r, O_a and O_l = O_c). InvalidArgument when the resolutions differ.
StatusOr<ChangeResult> DetectChanges(const octomap::OcTree* prior, const octomap::OcTree& current,
                                     const ChangeOptions& options);

// Folds DetectChanges over `sessions` in merge order, starting from `base` (the lifelong
// octree before sessions[0] was merged; null = empty map). Returns the last step's result,
// whose `lifelong` is the map after all of them; counts of the last step only, seconds of
// all steps. InvalidArgument when `sessions` is empty or holds a null.
StatusOr<ChangeResult> ReplayLifelong(const octomap::OcTree* base,
                                      const std::vector<const octomap::OcTree*>& sessions,
                                      const ChangeOptions& options);

// When a session counts as moved: any vertex whose pose changed so that a point at
// `lever_arm` metres from it moves more than `distance` (translation + angle × lever_arm).
struct MoveTolerance {
  double distance = 0.025;  // metres: half a 5 cm voxel
  double lever_arm = 5.0;   // metres: OctreeOptions::max_range
};

// The sessions of `after` that are also in `before` and whose vertices moved beyond the
// tolerance, in `after`'s merge order. A vertex missing from one of the states counts as
// moved.
std::vector<std::string> SessionsMoved(const MapState& before, const MapState& after,
                                       const MoveTolerance& tolerance = {});

// The full .ot bytes of a tree (keeps log-odds, so the lifelong map can keep being updated).
std::string SerializeOctree(const octomap::OcTree& tree);
// Parses SerializeOctree's bytes, or ExportBinaryOctree's (a .bt file), without printing
// anything; InvalidArgument when they are not an OcTree.
StatusOr<std::unique_ptr<octomap::OcTree>> DeserializeOctree(std::string_view bytes);
// The compact .bt bytes (occupied/free only) for export; the same tree gives the same bytes.
std::string ExportBinaryOctree(const octomap::OcTree& tree);
// Centres of the occupied finest voxels (pruned leaves expanded), in the tree's leaf order
// (the same tree gives the same order).
std::vector<Eigen::Vector3f> OccupiedVoxelCenters(const octomap::OcTree& tree);

}  // namespace exomap::core::change
