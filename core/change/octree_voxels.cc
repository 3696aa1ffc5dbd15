#include "core/change/octree_voxels.h"

#include <vector>

namespace exomap::core::change {
namespace {

using octomap::OcTree;
using octomap::OcTreeKey;
using octomap::OcTreeNode;

// Visits the 8^level finest voxels of the node whose lowest key is `base`.
void VisitFinest(const OcTreeKey& base, unsigned level, const VoxelVisitor& visit) {
  const unsigned n = 1u << level;
  for (unsigned dx = 0; dx < n; ++dx)
    for (unsigned dy = 0; dy < n; ++dy)
      for (unsigned dz = 0; dz < n; ++dz)
        visit(OcTreeKey(base[0] + dx, base[1] + dy, base[2] + dz));
}

template <typename Iterator>
void VisitOccupiedLeaves(const OcTree& tree, Iterator it, const Iterator& end,
                         const VoxelVisitor& visit) {
  for (; it != end; ++it) {
    if (it.getDepth() == 0 || !tree.isNodeOccupied(*it)) continue;  // a bare root is no voxel
    VisitFinest(it.getIndexKey(), tree.getTreeDepth() - it.getDepth(), visit);
  }
}

// dst's value where both trees know a voxel.
float Combine(const OcTree& dst, const OcTreeNode& d, const OcTree& src, const OcTreeNode& s) {
  if (dst.isNodeOccupied(d) && !src.isNodeOccupied(s)) return d.getLogOdds();
  return s.getLogOdds();
}

// Gives node d (and its subtree) src's uniform value s where d knows nothing, combined
// values where it does.
void ApplyUniform(OcTree& dst, OcTreeNode* d, const OcTree& src, const OcTreeNode& s) {
  if (!dst.nodeHasChildren(d)) {
    d->setLogOdds(Combine(dst, *d, src, s));
    return;
  }
  for (unsigned i = 0; i < 8; ++i) {
    if (dst.nodeChildExists(d, i)) {
      ApplyUniform(dst, dst.getNodeChild(d, i), src, s);
    } else {
      dst.createNodeChild(d, i)->setLogOdds(s.getLogOdds());
    }
  }
}

// Copies src's subtree under s into the fresh dst node d.
void CopySubtree(OcTree& dst, OcTreeNode* d, const OcTree& src, const OcTreeNode* s) {
  d->setLogOdds(s->getLogOdds());
  for (unsigned i = 0; i < 8; ++i) {
    if (src.nodeChildExists(s, i))
      CopySubtree(dst, dst.createNodeChild(d, i), src, src.getNodeChild(s, i));
  }
}

void Overlay(OcTree& dst, OcTreeNode* d, const OcTree& src, const OcTreeNode* s) {
  if (!src.nodeHasChildren(s)) {
    ApplyUniform(dst, d, src, *s);
    return;
  }
  if (!dst.nodeHasChildren(d)) dst.expandNode(d);  // a pruned (or coarse) dst leaf
  for (unsigned i = 0; i < 8; ++i) {
    if (!src.nodeChildExists(s, i)) continue;
    const OcTreeNode* s_child = src.getNodeChild(s, i);
    if (dst.nodeChildExists(d, i)) {
      Overlay(dst, dst.getNodeChild(d, i), src, s_child);
    } else {
      CopySubtree(dst, dst.createNodeChild(d, i), src, s_child);
    }
  }
}

}  // namespace

void ForEachOccupiedVoxel(const OcTree& tree, const VoxelVisitor& visit) {
  if (!tree.getRoot()) return;
  VisitOccupiedLeaves(tree, tree.begin_leafs(), tree.end_leafs(), visit);
}

void ForEachOccupiedVoxelInBoundsOf(const OcTree& tree, const OcTree& other,
                                    const VoxelVisitor& visit) {
  if (!tree.getRoot() || !other.getRoot()) return;
  double x0, y0, z0, x1, y1, z1;
  other.getMetricMin(x0, y0, z0);
  other.getMetricMax(x1, y1, z1);
  const octomap::point3d lo(x0, y0, z0), hi(x1, y1, z1);
  VisitOccupiedLeaves(tree, tree.begin_leafs_bbx(lo, hi), tree.end_leafs_bbx(), visit);
}

octomap::KeySet KeepLargeBlobs(const octomap::KeySet& keys, int min_voxels, size_t* dropped) {
  octomap::KeySet kept, visited;
  size_t n_dropped = 0;
  std::vector<OcTreeKey> component, stack;
  for (const auto& seed : keys) {
    if (!visited.insert(seed).second) continue;
    component.clear();
    stack.assign(1, seed);
    while (!stack.empty()) {
      const OcTreeKey key = stack.back();
      stack.pop_back();
      component.push_back(key);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const OcTreeKey next(key[0] + dx, key[1] + dy, key[2] + dz);
            if (keys.count(next) && visited.insert(next).second) stack.push_back(next);
          }
    }
    if (static_cast<int>(component.size()) >= min_voxels) {
      kept.insert(component.begin(), component.end());
    } else {
      n_dropped += component.size();
    }
  }
  if (dropped) *dropped = n_dropped;
  return kept;
}

std::unique_ptr<OcTree> OccupiedTreeFromKeys(const octomap::KeySet& keys, double resolution) {
  auto tree = std::make_unique<OcTree>(resolution);
  const float occupied = tree->getClampingThresMaxLog();
  for (const auto& key : keys) tree->setNodeValue(key, occupied, /*lazy_eval=*/true);
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

void OverlayOccupiedWins(std::unique_ptr<OcTree>& dst, const OcTree& src) {
  if (!src.getRoot() || !src.nodeHasChildren(src.getRoot())) return;  // src knows nothing
  if (!dst || !dst->getRoot()) {
    dst = std::make_unique<OcTree>(src);
    return;
  }
  Overlay(*dst, dst->getRoot(), src, src.getRoot());
  dst->updateInnerOccupancy();
  dst->prune();
}

size_t CountOccupiedVoxels(const OcTree& tree) {
  if (!tree.getRoot()) return 0;
  size_t count = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (it.getDepth() == 0 || !tree.isNodeOccupied(*it)) continue;
    count += size_t{1} << (3 * (tree.getTreeDepth() - it.getDepth()));
  }
  return count;
}

}  // namespace exomap::core::change
