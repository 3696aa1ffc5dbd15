#include "core/change/submap_placement.h"

#include <cmath>

namespace exomap::core::change {
namespace {

using octomap::OcTree;
using octomap::OcTreeKey;

// A new empty tree with `source`'s resolution and sensor model.
std::unique_ptr<OcTree> EmptyLike(const OcTree& source) {
  auto tree = std::make_unique<OcTree>(source.getResolution());
  tree->setProbHit(source.getProbHit());
  tree->setProbMiss(source.getProbMiss());
  tree->setClampingThresMin(source.getClampingThresMin());
  tree->setClampingThresMax(source.getClampingThresMax());
  tree->setOccupancyThres(source.getOccupancyThres());
  return tree;
}

// The mean of rotations that are close to each other (signs aligned to the first).
Eigen::Quaterniond MeanRotation(const std::vector<Eigen::Quaterniond>& rotations) {
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (const Eigen::Quaterniond& q : rotations) {
    const double sign = q.coeffs().dot(rotations.front().coeffs()) < 0 ? -1.0 : 1.0;
    sum += sign * q.coeffs();
  }
  Eigen::Quaterniond mean;
  mean.coeffs() = sum.normalized();
  return mean;
}

// Writes into `out` every finest voxel whose centre, mapped back through `inverse`, falls in
// the source leaf spanning [lo, hi).
void ResampleLeaf(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, float value,
                  const Eigen::Isometry3d& T, const Eigen::Isometry3d& inverse,
                  const Eigen::Matrix3d& abs_rotation, OcTree& out) {
  const Eigen::Vector3d centre = T * (0.5 * (lo + hi));
  const Eigen::Vector3d extent = abs_rotation * (0.5 * (hi - lo));
  OcTreeKey first, last;
  const Eigen::Vector3d a = centre - extent, b = centre + extent;
  if (!out.coordToKeyChecked(a.x(), a.y(), a.z(), first) ||
      !out.coordToKeyChecked(b.x(), b.y(), b.z(), last)) {
    return;  // outside the octree's addressable space
  }
  for (unsigned x = first[0]; x <= last[0]; ++x) {
    for (unsigned y = first[1]; y <= last[1]; ++y) {
      for (unsigned z = first[2]; z <= last[2]; ++z) {
        const OcTreeKey key(x, y, z);
        const octomap::point3d c = out.keyToCoord(key);
        const Eigen::Vector3d back = inverse * Eigen::Vector3d(c.x(), c.y(), c.z());
        if ((back.array() >= lo.array()).all() && (back.array() < hi.array()).all()) {
          out.setNodeValue(key, value, /*lazy_eval=*/true);
        }
      }
    }
  }
}

}  // namespace

std::optional<RigidCorrection> EstimateRigidCorrection(const std::map<int64_t, Pose>& built,
                                                       const std::map<int64_t, Pose>& now,
                                                       double lever_arm) {
  if (built.empty() || built.size() != now.size()) return std::nullopt;
  RigidCorrection correction;
  correction.identity = true;
  std::vector<Eigen::Quaterniond> rotations;
  for (auto b = built.begin(), n = now.begin(); b != built.end(); ++b, ++n) {
    if (b->first != n->first) return std::nullopt;
    correction.identity = correction.identity && b->second == n->second;
    rotations.push_back(n->second.rotation * b->second.rotation.inverse());
  }
  if (correction.identity) return correction;
  const Eigen::Quaterniond R = MeanRotation(rotations);
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (auto b = built.begin(), n = now.begin(); b != built.end(); ++b, ++n) {
    t += n->second.translation - R * b->second.translation;
  }
  t /= static_cast<double>(built.size());
  correction.T = Eigen::Translation3d(t) * R;
  for (auto b = built.begin(), n = now.begin(); b != built.end(); ++b, ++n) {
    const double shift = (n->second.translation - correction.T * b->second.translation).norm();
    const double angle = n->second.rotation.angularDistance(R * b->second.rotation);
    correction.worst_residual = std::max(correction.worst_residual, shift + angle * lever_arm);
  }
  return correction;
}

std::unique_ptr<OcTree> TransformOctree(const OcTree& source, const Eigen::Isometry3d& T) {
  if (T.isApprox(Eigen::Isometry3d::Identity(), 0)) return std::make_unique<OcTree>(source);
  std::unique_ptr<OcTree> out = EmptyLike(source);
  if (!source.getRoot()) return out;
  const double res = source.getResolution();
  const Eigen::Isometry3d inverse = T.inverse();
  const Eigen::Matrix3d abs_rotation = T.linear().cwiseAbs();
  for (auto it = source.begin_leafs(), end = source.end_leafs(); it != end; ++it) {
    if (it.getDepth() == 0) continue;  // a bare root is no voxel
    const octomap::point3d first = source.keyToCoord(it.getIndexKey());
    const Eigen::Vector3d lo = Eigen::Vector3d(first.x(), first.y(), first.z()).array() - 0.5 * res;
    const Eigen::Vector3d hi = lo.array() + it.getSize();
    ResampleLeaf(lo, hi, it->getLogOdds(), T, inverse, abs_rotation, *out);
  }
  out->updateInnerOccupancy();
  out->prune();
  return out;
}

}  // namespace exomap::core::change
