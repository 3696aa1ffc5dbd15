#pragma once
// Voxel-level helpers on OctoMap trees used by change detection (internal to core/change).

#include <octomap/OcTree.h>

#include <cstddef>
#include <functional>
#include <memory>

namespace exomap::core::change {

using VoxelVisitor = std::function<void(const octomap::OcTreeKey&)>;

// Calls `visit` with the key of every occupied finest voxel of `tree` (a pruned leaf is
// expanded into the voxels it stands for).
void ForEachOccupiedVoxel(const octomap::OcTree& tree, const VoxelVisitor& visit);

// As ForEachOccupiedVoxel, restricted to leaves that intersect `other`'s bounding box.
void ForEachOccupiedVoxelInBoundsOf(const octomap::OcTree& tree, const octomap::OcTree& other,
                                    const VoxelVisitor& visit);

// The keys of `keys` that belong to 26-connected components of at least `min_voxels` voxels;
// *dropped receives how many were left out.
octomap::KeySet KeepLargeBlobs(const octomap::KeySet& keys, int min_voxels, size_t* dropped);

// A tree of the given resolution whose only nodes are `keys`, occupied (clamped maximum).
std::unique_ptr<octomap::OcTree> OccupiedTreeFromKeys(const octomap::KeySet& keys,
                                                      double resolution);

// Writes `src` into `dst` leaf by leaf: where dst is unknown it takes src's value; where
// both are known it takes src's value unless dst is occupied and src free (occupied
// overwrites free). Inner nodes are updated and dst pruned afterwards; an empty (or null)
// dst becomes a copy of src.
void OverlayOccupiedWins(std::unique_ptr<octomap::OcTree>& dst, const octomap::OcTree& src);

// The number of occupied finest voxels (pruned leaves count for all they stand for).
size_t CountOccupiedVoxels(const octomap::OcTree& tree);

}  // namespace exomap::core::change
