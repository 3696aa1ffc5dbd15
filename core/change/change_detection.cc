// Octree differencing and the lifelong update (paper eqs. 2-3).

#include "core/change/change_detection.h"

#include <cmath>

#include "core/change/octree_voxels.h"
#include "core/common/stopwatch.h"

namespace exomap::core::change {
namespace {

using octomap::OcTree;

// Log-odds thresholds of ChangeOptions.
struct Evidence {
  float occupied_above, free_below;
};

// Occupied voxels of `occupied_in` that `observed_in` knows and holds free; *compared
// counts the occupied voxels `observed_in` knows at all.
octomap::KeySet OccupiedThenFree(const OcTree& occupied_in, const OcTree& observed_in,
                                 const Evidence& evidence, size_t* compared) {
  octomap::KeySet keys;
  ForEachOccupiedVoxelInBoundsOf(occupied_in, observed_in, [&](const octomap::OcTreeKey& key) {
    const octomap::OcTreeNode* node = observed_in.search(key);
    if (!node) return;  // unknown to the other tree: not compared
    if (occupied_in.search(key)->getLogOdds() <= evidence.occupied_above) return;
    ++*compared;
    if (node->getLogOdds() < evidence.free_below) keys.insert(key);
  });
  return keys;
}

// Whether `tree` holds an occupied voxel within `radius` voxels (Chebyshev) of `key`.
bool OccupiedNear(const OcTree& tree, const octomap::OcTreeKey& key, int radius,
                  const Evidence& evidence) {
  for (int dx = -radius; dx <= radius; ++dx) {
    for (int dy = -radius; dy <= radius; ++dy) {
      for (int dz = -radius; dz <= radius; ++dz) {
        const octomap::OcTreeKey k(static_cast<octomap::key_type>(key[0] + dx),
                                   static_cast<octomap::key_type>(key[1] + dy),
                                   static_cast<octomap::key_type>(key[2] + dz));
        const octomap::OcTreeNode* node = tree.search(k);
        if (node && node->getLogOdds() > evidence.occupied_above) return true;
      }
    }
  }
  return false;
}

// The voxels of `changed` with no occupied voxel of `other` within `radius` voxels: a
// surface that only shifted that far (depth noise, a grazing ray, sub-voxel misalignment)
// did not change. A radius of 0 keeps every voxel.
octomap::KeySet AwayFromSurfacesOf(const octomap::KeySet& changed, const OcTree& other,
                                   int radius, const Evidence& evidence) {
  if (radius <= 0) return changed;
  octomap::KeySet kept;
  for (const auto& key : changed) {
    if (!OccupiedNear(other, key, radius, evidence)) kept.insert(key);
  }
  return kept;
}

// The occupied voxels of `prior` stacked on the `removed` ones (contiguous upwards) that
// `current` never observed.
octomap::KeySet RestingOn(const octomap::KeySet& removed, const OcTree& prior,
                          const OcTree& current, const Evidence& evidence) {
  octomap::KeySet resting;
  for (const octomap::OcTreeKey& base : removed) {
    octomap::OcTreeKey key = base;
    while (key[2] < 0xFFFF) {
      ++key[2];
      const octomap::OcTreeNode* above = prior.search(key);
      if (!above || above->getLogOdds() <= evidence.occupied_above) break;
      if (current.search(key) != nullptr || removed.count(key)) break;  // O_c decides it
      if (!resting.insert(key).second) break;  // the column above is already done
    }
  }
  return resting;
}

Status CheckInputs(const OcTree* prior, const OcTree& current, const ChangeOptions& options) {
  if (options.min_blob_voxels < 1) return InvalidArgument("min_blob_voxels must be at least 1");
  if (options.surface_tolerance_voxels < 0 || options.surface_tolerance_voxels > 3)
    return InvalidArgument("surface_tolerance_voxels must be 0 to 3");
  if (!(options.max_free_probability > 0 &&
        options.max_free_probability <= options.min_occupied_probability &&
        options.min_occupied_probability < 1)) {
    return InvalidArgument(
        "evidence thresholds need 0 < max_free_probability <= min_occupied_probability < 1");
  }
  if (prior && std::abs(prior->getResolution() - current.getResolution()) > 1e-9) {
    return InvalidArgument("octree resolutions differ: prior " +
                           std::to_string(prior->getResolution()) + " m, current " +
                           std::to_string(current.getResolution()) + " m");
  }
  return Status::Ok();
}

}  // namespace

StatusOr<ChangeResult> DetectChanges(const OcTree* prior, const OcTree& current,
                                     const ChangeOptions& options) {
  const Stopwatch watch;
  EXOMAP_RETURN_IF_ERROR(CheckInputs(prior, current, options));
  const double resolution = current.getResolution();
  ChangeResult result;
  ChangeCounts& counts = result.counts;
  octomap::KeySet removed, added;
  if (prior && prior->getRoot()) {
    const Evidence evidence{octomap::logodds(options.min_occupied_probability),
                            octomap::logodds(options.max_free_probability)};
    const octomap::KeySet observed_free =
        OccupiedThenFree(*prior, current, evidence, &counts.compared_occupied);
    const int tolerance = options.surface_tolerance_voxels;
    removed = KeepLargeBlobs(AwayFromSurfacesOf(observed_free, current, tolerance, evidence),
                             options.min_blob_voxels, &counts.removed_filtered);
    const octomap::KeySet occupied_then_free =
        OccupiedThenFree(current, *prior, evidence, &counts.compared_occupied);
    added = KeepLargeBlobs(AwayFromSurfacesOf(occupied_then_free, *prior, tolerance, evidence),
                           options.min_blob_voxels, &counts.added_filtered);
    // Õp = Op − Or. The removed voxels are given O_c's (free) value instead of being
    // deleted: the overlay below would write exactly that value into the deleted voxels, and
    // OctoMap 1.9's deleteNode leaves a node's emptied child array behind (an assertion in
    // Debian's build, a leak otherwise).
    // The blob filter cleans the reported changes only: every voxel the new session saw
    // free leaves the lifelong map, so a removed object leaves no small remnants behind.
    result.lifelong = std::make_unique<OcTree>(*prior);
    for (const auto& key : observed_free) {
      result.lifelong->setNodeValue(key, current.search(key)->getLogOdds(), /*lazy_eval=*/true);
    }
    if (options.remove_resting_on_removed) {
      const octomap::KeySet resting = RestingOn(removed, *prior, current, evidence);
      const float free_value = prior->getClampingThresMinLog();
      for (const auto& key : resting) {
        result.lifelong->setNodeValue(key, free_value, /*lazy_eval=*/true);
        removed.insert(key);
      }
    }
  }
  OverlayOccupiedWins(result.lifelong, current);  // Ol = Õp + Oc
  if (!result.lifelong) result.lifelong = std::make_unique<OcTree>(resolution);
  counts.removed = removed.size();
  counts.added = added.size();
  counts.lifelong_occupied = CountOccupiedVoxels(*result.lifelong);
  result.removed = OccupiedTreeFromKeys(removed, resolution);
  result.added = OccupiedTreeFromKeys(added, resolution);
  result.seconds = watch.Seconds();
  return result;
}

StatusOr<ChangeResult> ReplayLifelong(const OcTree* base,
                                      const std::vector<const OcTree*>& sessions,
                                      const ChangeOptions& options) {
  if (sessions.empty()) return InvalidArgument("ReplayLifelong needs at least one session");
  std::unique_ptr<OcTree> lifelong;
  double seconds = 0;
  for (size_t i = 0; i < sessions.size(); ++i) {
    if (!sessions[i]) return InvalidArgument("session octree " + std::to_string(i) + " is null");
    auto step = DetectChanges(lifelong ? lifelong.get() : base, *sessions[i], options);
    if (!step.ok()) return step.status();
    seconds += step->seconds;
    if (i + 1 == sessions.size()) {
      step->seconds = seconds;
      return std::move(step).value();
    }
    lifelong = std::move(step->lifelong);
  }
  return Internal("unreachable");
}

}  // namespace exomap::core::change
