#include "core/change/submap_placement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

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

// The index of the anchor nearest to p.
size_t Nearest(const std::vector<Eigen::Vector3d>& anchors, const Eigen::Vector3d& p) {
  size_t best = 0;
  double best_d = std::numeric_limits<double>::max();
  for (size_t i = 0; i < anchors.size(); ++i) {
    const double d = (anchors[i] - p).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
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

std::optional<PiecewiseCorrection> EstimatePiecewiseCorrection(const std::map<int64_t, Pose>& built,
                                                               const std::map<int64_t, Pose>& now,
                                                               int vertices_per_piece,
                                                               double lever_arm) {
  if (built.empty() || built.size() != now.size() || vertices_per_piece < 1) return std::nullopt;
  const size_t n = built.size(), per = static_cast<size_t>(vertices_per_piece);
  size_t pieces = std::max<size_t>(1, (n + per / 2) / per);
  PiecewiseCorrection correction;
  correction.identity = true;
  auto b = built.begin(), w = now.begin();
  for (size_t piece = 0; piece < pieces; ++piece) {
    const size_t count = piece + 1 == pieces ? n - piece * per : per;
    std::map<int64_t, Pose> piece_built, piece_now;
    for (size_t i = 0; i < count; ++i, ++b, ++w) {
      piece_built.insert(*b);
      piece_now.insert(*w);
      correction.anchors.push_back(b->second.translation);
      correction.piece_of_anchor.push_back(static_cast<int>(piece));
    }
    std::optional<RigidCorrection> rigid =
        EstimateRigidCorrection(piece_built, piece_now, lever_arm);
    if (!rigid) return std::nullopt;
    correction.transforms.push_back(rigid->T);
    correction.worst_residual = std::max(correction.worst_residual, rigid->worst_residual);
    correction.identity = correction.identity && rigid->identity;
  }
  return correction;
}

std::unique_ptr<OcTree> WarpOctree(const OcTree& source, const PiecewiseCorrection& correction) {
  if (correction.identity) return std::make_unique<OcTree>(source);
  std::unique_ptr<OcTree> out = EmptyLike(source);
  if (!source.getRoot() || correction.transforms.empty()) return out;
  std::vector<Eigen::Isometry3d> inverses;
  std::vector<Eigen::Matrix3d> abs_rotations;
  for (const Eigen::Isometry3d& T : correction.transforms) {
    inverses.push_back(T.inverse());
    abs_rotations.push_back(T.linear().cwiseAbs());
  }
  const double res = source.getResolution();
  for (auto it = source.begin_leafs(), end = source.end_leafs(); it != end; ++it) {
    if (it.getDepth() == 0) continue;  // a bare root is no voxel
    const octomap::point3d first = source.keyToCoord(it.getIndexKey());
    const Eigen::Vector3d lo = Eigen::Vector3d(first.x(), first.y(), first.z()).array() - 0.5 * res;
    const Eigen::Vector3d hi = lo.array() + it.getSize();
    const size_t piece =
        correction.transforms.size() == 1
            ? 0
            : correction.piece_of_anchor[Nearest(correction.anchors, 0.5 * (lo + hi))];
    ResampleLeaf(lo, hi, it->getLogOdds(), correction.transforms[piece], inverses[piece],
                 abs_rotations[piece], *out);
  }
  out->updateInnerOccupancy();
  out->prune();
  return out;
}

std::unique_ptr<OcTree> TransformOctree(const OcTree& source, const Eigen::Isometry3d& T) {
  PiecewiseCorrection rigid;
  rigid.transforms = {T};
  rigid.identity = T.isApprox(Eigen::Isometry3d::Identity(), 0);
  return WarpOctree(source, rigid);
}

}  // namespace exomap::core::change
