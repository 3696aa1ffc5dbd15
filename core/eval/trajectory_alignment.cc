// Time association and point-set alignment for trajectory evaluation.

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "core/eval/trajectory_metrics.h"

namespace exomap::core {
namespace {

// Returns true when times strictly increase.
bool StrictlyIncreasing(const std::vector<StampedPose>& trajectory) {
  for (size_t i = 1; i < trajectory.size(); ++i) {
    if (!(trajectory[i].t > trajectory[i - 1].t)) return false;
  }
  return true;
}

// Linear translation, slerp rotation between a and b at fraction f in [0, 1].
Pose Interpolate(const Pose& a, const Pose& b, double f) {
  Pose p;
  p.translation = (1.0 - f) * a.translation + f * b.translation;
  p.rotation = a.rotation.slerp(f, b.rotation).normalized();
  return p;
}

// The ground truth for time t, or false when none is close enough.
bool FindGroundTruth(const std::vector<StampedPose>& gt, double t,
                     const TrajectoryEvalOptions& options, Pose* out) {
  auto upper = std::lower_bound(gt.begin(), gt.end(), t,
                                [](const StampedPose& s, double time) { return s.t < time; });
  const StampedPose* after = upper == gt.end() ? nullptr : &*upper;
  const StampedPose* before = upper == gt.begin() ? nullptr : &*(upper - 1);
  const double dt_after = after ? after->t - t : INFINITY;
  const double dt_before = before ? t - before->t : INFINITY;
  if (std::min(dt_after, dt_before) > options.max_dt) return false;
  const bool bracketed = before && after && dt_after > 0;
  if (options.association == AssociationMethod::kInterpolate && bracketed) {
    *out = Interpolate(before->pose, after->pose, dt_before / (after->t - before->t));
  } else {
    *out = dt_after <= dt_before ? after->pose : before->pose;
  }
  return true;
}

}  // namespace

Status TrajectoryEvalOptions::Validate() const {
  if (!(max_dt > 0) || !std::isfinite(max_dt)) {
    return InvalidArgument("max_dt must be a positive number of seconds, got " +
                           std::to_string(max_dt));
  }
  if (!(segment_length > 0) || !std::isfinite(segment_length)) {
    return InvalidArgument("segment_length must be a positive number of metres, got " +
                           std::to_string(segment_length));
  }
  return Status::Ok();
}

StatusOr<Association> AssociateByTime(const std::vector<StampedPose>& estimate,
                                      const std::vector<StampedPose>& ground_truth,
                                      const TrajectoryEvalOptions& options) {
  EXOMAP_RETURN_IF_ERROR(options.Validate());
  if (!StrictlyIncreasing(estimate)) {
    return InvalidArgument("estimate timestamps must strictly increase");
  }
  if (!StrictlyIncreasing(ground_truth)) {
    return InvalidArgument("ground-truth timestamps must strictly increase");
  }
  Association result;
  for (const StampedPose& e : estimate) {
    Pose gt;
    if (!FindGroundTruth(ground_truth, e.t, options, &gt)) {
      ++result.unmatched_estimates;
      continue;
    }
    result.times.push_back(e.t);
    result.estimate.push_back(e.pose);
    result.ground_truth.push_back(gt);
  }
  return result;
}

Pose Alignment::Apply(const Pose& pose) const {
  Pose out;
  out.translation = scale * (T_gt_est.linear() * pose.translation) + T_gt_est.translation();
  out.rotation = (Eigen::Quaterniond(T_gt_est.linear()) * pose.rotation).normalized();
  return out;
}

StatusOr<Alignment> AlignPoints(const std::vector<Eigen::Vector3d>& from,
                                const std::vector<Eigen::Vector3d>& to, bool with_scale) {
  if (from.size() != to.size()) {
    return InvalidArgument("alignment needs as many source as target points");
  }
  const size_t n = from.size();
  if (n < 3) {
    return FailedPrecondition("only " + std::to_string(n) +
                              " matched pose(s); alignment needs at least 3");
  }
  Eigen::Matrix3Xd source(3, n), target(3, n);
  for (size_t i = 0; i < n; ++i) {
    source.col(static_cast<Eigen::Index>(i)) = from[i];
    target.col(static_cast<Eigen::Index>(i)) = to[i];
  }
  const Eigen::Matrix3Xd source_centred = source.colwise() - source.rowwise().mean();
  const Eigen::Matrix3Xd target_centred = target.colwise() - target.rowwise().mean();
  if (with_scale && !(source_centred.squaredNorm() / static_cast<double>(n) > 1e-18)) {
    return FailedPrecondition("estimate positions all coincide; scale is undefined");
  }
  // Umeyama's cross-covariance: (nearly) rank one when the points are (nearly) collinear.
  const Eigen::Matrix3d sigma =
      target_centred * source_centred.transpose() / static_cast<double>(n);
  const Eigen::Vector3d d = sigma.jacobiSvd().singularValues();
  const Eigen::Matrix4d fit = Eigen::umeyama(source, target, with_scale);

  Alignment alignment;
  alignment.degenerate = !(d(1) > 1e-6 * d(0)) || d(0) <= 0;
  alignment.scale = with_scale ? fit.block<3, 1>(0, 0).norm() : 1.0;
  alignment.T_gt_est.linear() = fit.topLeftCorner<3, 3>() / alignment.scale;
  alignment.T_gt_est.translation() = fit.topRightCorner<3, 1>();
  return alignment;
}

}  // namespace exomap::core
