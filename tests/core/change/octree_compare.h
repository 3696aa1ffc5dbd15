#pragma once
// Comparing two octrees voxel by voxel, for tests of what moves or re-folds them.

#include <octomap/OcTree.h>

#include <cstddef>

#include "core/change/octree_voxels.h"

namespace exomap::core::change::testing {

// The keys of the occupied finest voxels of `tree`.
inline octomap::KeySet OccupiedKeys(const octomap::OcTree& tree) {
  octomap::KeySet keys;
  ForEachOccupiedVoxel(tree, [&](const octomap::OcTreeKey& k) { keys.insert(k); });
  return keys;
}

// The fraction of `keys` with a key of `other` within one voxel (Chebyshev); 1 for none.
inline double FractionWithinOneVoxel(const octomap::KeySet& keys, const octomap::KeySet& other) {
  size_t near = 0;
  for (const octomap::OcTreeKey& k : keys) {
    bool found = false;
    for (int dx = -1; dx <= 1 && !found; ++dx)
      for (int dy = -1; dy <= 1 && !found; ++dy)
        for (int dz = -1; dz <= 1 && !found; ++dz)
          found = other.count(octomap::OcTreeKey(k[0] + dx, k[1] + dy, k[2] + dz)) > 0;
    near += found;
  }
  return keys.empty() ? 1.0 : double(near) / keys.size();
}

}  // namespace exomap::core::change::testing
