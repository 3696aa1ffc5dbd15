#include "sim/trajectory.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace exomap::sim {

using core::InvalidArgument;
using core::StatusOr;

StatusOr<core::Pose> InterpolatePose(const Trajectory& trajectory, double t, double tolerance) {
  if (trajectory.empty()) return InvalidArgument("cannot interpolate an empty trajectory");
  const double t0 = trajectory.front().t, t1 = trajectory.back().t;
  if (t < t0 - tolerance || t > t1 + tolerance) {
    std::ostringstream m;
    m << std::setprecision(15) << "time " << t << " is outside the trajectory [" << t0 << ", "
      << t1 << "]";
    return core::Status(core::StatusCode::kInvalidArgument, m.str());
  }
  if (t <= t0) return trajectory.front().pose;
  if (t >= t1) return trajectory.back().pose;
  auto it = std::lower_bound(trajectory.begin(), trajectory.end(), t,
                             [](const StampedPose& a, double v) { return a.t < v; });
  const StampedPose& b = *it;
  if (b.t == t) return b.pose;
  const StampedPose& a = *(it - 1);
  const double s = (t - a.t) / (b.t - a.t);
  core::Pose p;
  p.translation = (1 - s) * a.pose.translation + s * b.pose.translation;
  p.rotation = a.pose.rotation.slerp(s, b.pose.rotation).normalized();
  return p;
}

StatusOr<Trajectory> InterpolateAt(const Trajectory& trajectory, const std::vector<double>& times,
                                   double tolerance) {
  Trajectory out;
  out.reserve(times.size());
  for (double t : times) {
    StatusOr<core::Pose> p = InterpolatePose(trajectory, t, tolerance);
    if (!p.ok()) return p.status();
    out.push_back({t, *p});
  }
  return out;
}

double PathLength(const Trajectory& trajectory) {
  double sum = 0;
  for (size_t i = 1; i < trajectory.size(); ++i) {
    sum += (trajectory[i].pose.translation - trajectory[i - 1].pose.translation).norm();
  }
  return sum;
}

}  // namespace exomap::sim
