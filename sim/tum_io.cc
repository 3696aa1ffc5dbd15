#include "sim/tum_io.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace exomap::sim {
namespace {

using core::InvalidArgument;
using core::Status;
using core::StatusOr;

std::string Where(const std::string& source, int line) {
  return source + ":" + std::to_string(line) + ": ";
}

// Parses exactly eight numbers from `text`; false when there are fewer/more or non-numbers.
bool ParseEight(const std::string& text, double v[8]) {
  std::istringstream ss(text);
  for (int i = 0; i < 8; ++i) {
    if (!(ss >> v[i])) return false;
  }
  std::string rest;
  return !(ss >> rest);
}

}  // namespace

StatusOr<Trajectory> ParseTum(std::istream& in, const std::string& source_name) {
  Trajectory out;
  std::string line;
  int line_no = 0;
  bool header_skipped = false;
  while (std::getline(in, line)) {
    ++line_no;
    std::replace(line.begin(), line.end(), ',', ' ');
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    double v[8];
    if (!ParseEight(line, v)) {
      const bool alpha = std::isalpha(static_cast<unsigned char>(line[first]));
      if (out.empty() && !header_skipped && alpha) {  // e.g. "timestamp tx ty ..."
        header_skipped = true;
        continue;
      }
      return InvalidArgument(Where(source_name, line_no) +
                             "expected 8 numbers 't tx ty tz qx qy qz qw', got '" + line + "'");
    }
    for (double x : v) {
      if (!std::isfinite(x)) {
        return InvalidArgument(Where(source_name, line_no) + "non-finite number");
      }
    }
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);  // w, x, y, z
    if (q.norm() < 1e-6) {
      return InvalidArgument(Where(source_name, line_no) + "zero quaternion");
    }
    if (!out.empty() && v[0] <= out.back().t) {
      return InvalidArgument(Where(source_name, line_no) + "timestamps must increase (" +
                             std::to_string(v[0]) + " after " + std::to_string(out.back().t) +
                             ")");
    }
    StampedPose sp;
    sp.t = v[0];
    sp.pose.translation = Eigen::Vector3d(v[1], v[2], v[3]);
    sp.pose.rotation = q.normalized();
    out.push_back(sp);
  }
  if (out.empty()) return InvalidArgument(source_name + ": no poses in trajectory");
  return out;
}

StatusOr<Trajectory> ReadTum(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return core::NotFound("cannot open trajectory file " + path.string());
  return ParseTum(in, path.string());
}

void WriteTum(std::ostream& out, const Trajectory& trajectory) {
  out << "# timestamp tx ty tz qx qy qz qw\n";
  out << std::setprecision(17);
  for (const StampedPose& sp : trajectory) {
    const Eigen::Vector3d& p = sp.pose.translation;
    const Eigen::Quaterniond& q = sp.pose.rotation;
    out << sp.t << ' ' << p.x() << ' ' << p.y() << ' ' << p.z() << ' ' << q.x() << ' ' << q.y()
        << ' ' << q.z() << ' ' << q.w() << '\n';
  }
}

Status WriteTumFile(const std::filesystem::path& path, const Trajectory& trajectory) {
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  std::ofstream out(path);
  if (!out) return core::FailedPrecondition("cannot write trajectory file " + path.string());
  WriteTum(out, trajectory);
  out.close();
  if (!out) return core::FailedPrecondition("error writing trajectory file " + path.string());
  return Status::Ok();
}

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
