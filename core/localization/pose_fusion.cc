#include "core/localization/pose_fusion.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <set>

namespace exomap::core::localization {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// The perturbation of pose.h's convention, T = T_ref * (Exp(r), t): (t, r) of T_ref^-1 * T.
Vector6d Delta(const Eigen::Isometry3d& T_ref, const Eigen::Isometry3d& T) {
  const Eigen::Isometry3d E = T_ref.inverse() * T;
  const Eigen::AngleAxisd aa(E.rotation());
  Vector6d d;
  d.head<3>() = E.translation();
  d.tail<3>() = aa.angle() * aa.axis();
  return d;
}

// T_ref * (Exp(r), t).
Eigen::Isometry3d Apply(const Eigen::Isometry3d& T_ref, const Vector6d& d) {
  Eigen::Isometry3d E = Eigen::Isometry3d::Identity();
  const double angle = d.tail<3>().norm();
  if (angle > 0) E.linear() = Eigen::AngleAxisd(angle, d.tail<3>() / angle).toRotationMatrix();
  E.translation() = d.head<3>();
  return T_ref * E;
}

Matrix6d InverseOrZero(const Matrix6d& m) {
  const Matrix6d sym = 0.5 * (m + m.transpose());
  Eigen::LDLT<Matrix6d> ldlt(sym);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || ldlt.vectorD().minCoeff() <= 0) {
    return Matrix6d::Zero();
  }
  return ldlt.solve(Matrix6d::Identity());
}

double RotationAngle(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle();
}

// Indices of the hypotheses that agree with hypothesis `center` (itself included).
std::vector<int> ClusterAround(const std::vector<PoseHypothesis>& h, int center,
                               const FusionOptions& options) {
  std::vector<int> members;
  for (int i = 0; i < static_cast<int>(h.size()); ++i) {
    const double distance = std::max(h[center].distance_to_newest, h[i].distance_to_newest);
    if (Agree(h[center].T_map_odom, h[i].T_map_odom, options, distance)) members.push_back(i);
  }
  return members;
}

int InlierSum(const std::vector<PoseHypothesis>& h, const std::vector<int>& members) {
  int sum = 0;
  for (int i : members) sum += h[i].inliers;
  return sum;
}

int DistinctKeyframes(const std::vector<PoseHypothesis>& h, const std::vector<int>& members) {
  std::set<int> keyframes;
  for (int i : members) keyframes.insert(h[i].query_index);
  return static_cast<int>(keyframes.size());
}

// True when the cluster is support enough for an answer on its own.
bool Supported(const std::vector<PoseHypothesis>& h, const std::vector<int>& members,
               int keyframes_queried, const FusionOptions& options, std::string* why) {
  const int needed_keyframes = std::min(options.min_keyframes, keyframes_queried);
  const int keyframes = DistinctKeyframes(h, members);
  if (keyframes < needed_keyframes) {
    *why = "only " + std::to_string(keyframes) + " of " + std::to_string(keyframes_queried) +
           " query keyframes agree (needed " + std::to_string(needed_keyframes) + ")";
    return false;
  }
  const int strongest = h[members.front()].inliers;
  if (static_cast<int>(members.size()) < options.min_agreeing &&
      strongest < options.strong_inliers) {
    *why = "a single registration with " + std::to_string(strongest) + " inliers (needed " +
           std::to_string(options.strong_inliers) + ", or " + std::to_string(options.min_agreeing) +
           " agreeing registrations)";
    return false;
  }
  return true;
}

}  // namespace

Status FusionOptions::Validate() const {
  if (!(agree_translation > 0) || !(agree_rotation > 0)) {
    return InvalidArgument("fusion: the agreement gate must be positive");
  }
  if (!(drift_per_metre >= 0) || !(rotation_drift_per_metre >= 0)) {
    return InvalidArgument("fusion: the drift rates must be >= 0");
  }
  if (min_agreeing < 1 || strong_inliers < 1 || min_keyframes < 1) {
    return InvalidArgument("fusion: min_agreeing, strong_inliers and min_keyframes must be >= 1");
  }
  if (!(ambiguity_ratio > 0) || ambiguity_ratio > 1) {
    return InvalidArgument("fusion: ambiguity_ratio must be in (0, 1]");
  }
  return Status::Ok();
}

bool Agree(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const FusionOptions& options,
           double distance) {
  return (a.translation() - b.translation()).norm() <=
             options.agree_translation + 3 * options.drift_per_metre * distance &&
         RotationAngle(a, b) <=
             options.agree_rotation + 3 * options.rotation_drift_per_metre * distance;
}

void WeightedMean(const std::vector<Eigen::Isometry3d>& poses,
                  const std::vector<Matrix6d>& covariances, Eigen::Isometry3d* mean,
                  Matrix6d* covariance) {
  std::vector<Matrix6d> information(poses.size());
  for (size_t i = 0; i < poses.size(); ++i) information[i] = InverseOrZero(covariances[i]);
  Eigen::Isometry3d estimate = poses.front();
  Matrix6d summed = Matrix6d::Zero();
  for (int iteration = 0; iteration < 5; ++iteration) {
    summed.setZero();
    Vector6d gradient = Vector6d::Zero();
    for (size_t i = 0; i < poses.size(); ++i) {
      summed += information[i];
      gradient += information[i] * Delta(estimate, poses[i]);
    }
    const Matrix6d summed_inverse = InverseOrZero(summed);
    if (summed_inverse.isZero()) break;
    const Vector6d step = summed_inverse * gradient;
    estimate = Apply(estimate, step);
    if (step.norm() < 1e-9) break;
  }
  *mean = estimate;
  *covariance = InverseOrZero(summed);
}

FusedPose FuseHypotheses(const std::vector<PoseHypothesis>& h, int keyframes_queried,
                         const FusionOptions& options) {
  FusedPose out;
  if (h.empty()) {
    out.reason = "no query keyframe registered against the map";
    return out;
  }
  // Every hypothesis's cluster, computed once: the centre is the one most others agree
  // with (ties: the larger inlier sum); the others are the candidate rivals.
  std::vector<std::vector<int>> clusters;
  for (int i = 0; i < static_cast<int>(h.size()); ++i)
    clusters.push_back(ClusterAround(h, i, options));
  int best = 0;
  for (int i = 1; i < static_cast<int>(h.size()); ++i) {
    if (clusters[i].size() > clusters[best].size() ||
        (clusters[i].size() == clusters[best].size() &&
         InlierSum(h, clusters[i]) > InlierSum(h, clusters[best]))) {
      best = i;
    }
  }
  std::vector<int> best_members = clusters[best];
  std::sort(best_members.begin(), best_members.end(),
            [&](int a, int b) { return h[a].inliers > h[b].inliers; });
  const int best_inliers = InlierSum(h, best_members);
  // A rival: a hypothesis outside the best cluster whose own cluster has comparable support.
  for (int i = 0; i < static_cast<int>(h.size()); ++i) {
    if (std::find(best_members.begin(), best_members.end(), i) != best_members.end()) continue;
    const std::vector<int>& rival = clusters[i];
    const int rival_inliers = InlierSum(h, rival);
    const bool shares = std::any_of(rival.begin(), rival.end(), [&](int r) {
      return std::find(best_members.begin(), best_members.end(), r) != best_members.end();
    });
    if (!shares && rival_inliers >= options.ambiguity_ratio * best_inliers) {
      const double apart =
          (h[i].T_map_odom.translation() - h[best].T_map_odom.translation()).norm();
      out.failure = FusionFailure::kAmbiguous;
      out.reason = "two places fit: " + std::to_string(best_inliers) + " and " +
                   std::to_string(rival_inliers) + " inliers, " +
                   std::to_string(apart).substr(0, 5) + " m apart";
      return out;
    }
  }
  std::string why;
  if (!Supported(h, best_members, keyframes_queried, options, &why)) {
    out.failure = FusionFailure::kTooLittleSupport;
    out.reason = why;
    return out;
  }
  std::vector<Eigen::Isometry3d> poses;
  std::vector<Matrix6d> covariances;
  for (int i : best_members) {
    poses.push_back(h[i].T_map_odom);
    Matrix6d c = h[i].covariance;
    const double t = options.drift_per_metre * h[i].distance_to_newest;
    const double r = options.rotation_drift_per_metre * h[i].distance_to_newest;
    c.diagonal() +=
        (Eigen::Matrix<double, 6, 1>() << t * t, t * t, t * t, r * r, r * r, r * r).finished();
    covariances.push_back(c);
  }
  WeightedMean(poses, covariances, &out.T_map_odom, &out.covariance);
  out.failure = FusionFailure::kNone;
  out.members = best_members;
  out.inliers = best_inliers;
  return out;
}

}  // namespace exomap::core::localization
