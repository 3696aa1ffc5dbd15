#include "import/gravity.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

namespace exomap::import {
namespace {

constexpr double kInlierDistance = 0.03;  // metres
constexpr int kIterations = 400;
const double kMaxFloorAngleCos = std::cos(45.0 * M_PI / 180.0);

struct Plane {
  Eigen::Vector3d normal;  // unit, on the prior's side
  double d = 0;            // normal . p + d = 0 on the plane
};

int CountInliers(const std::vector<Eigen::Vector3d>& points, const Plane& plane,
                 std::vector<int>* inliers) {
  int n = 0;
  if (inliers) inliers->clear();
  for (size_t i = 0; i < points.size(); ++i) {
    if (std::abs(plane.normal.dot(points[i]) + plane.d) < kInlierDistance) {
      ++n;
      if (inliers) inliers->push_back(static_cast<int>(i));
    }
  }
  return n;
}

// The least-squares plane through the inliers (smallest principal axis), normal on the
// prior's side.
Plane Refine(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& inliers,
             const Eigen::Vector3d& prior) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : inliers) mean += points[i];
  mean /= inliers.size();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i : inliers) cov += (points[i] - mean) * (points[i] - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Plane p;
  p.normal = eig.eigenvectors().col(0).normalized();
  if (p.normal.dot(prior) < 0) p.normal = -p.normal;
  p.d = -p.normal.dot(mean);
  return p;
}

}  // namespace

double UpEstimate::TiltDeg() const {
  return std::acos(std::clamp(up.normalized().z(), -1.0, 1.0)) * 180.0 / M_PI;
}

std::optional<UpEstimate> UpFromImu(const std::vector<Eigen::Vector3d>& specific_force_m) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& f : specific_force_m) sum += f;
  if (specific_force_m.empty() || sum.norm() < 1e-6 * specific_force_m.size()) return std::nullopt;
  UpEstimate e;
  e.up = sum.normalized();
  e.source = "IMU (" + std::to_string(specific_force_m.size()) + " samples)";
  return e;
}

std::optional<UpEstimate> UpFromFloor(const std::vector<Eigen::Vector3d>& points_m,
                                      const std::vector<Eigen::Vector3d>& base_positions_m,
                                      const Eigen::Vector3d& prior_up) {
  const Eigen::Vector3d prior = prior_up.normalized();
  const int min_inliers = std::max<int>(300, static_cast<int>(0.03 * points_m.size()));
  if (static_cast<int>(points_m.size()) < min_inliers || base_positions_m.empty()) {
    return std::nullopt;
  }
  Eigen::Vector3d bases = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& b : base_positions_m) bases += b;
  bases /= base_positions_m.size();
  std::mt19937 rng(12345);
  std::uniform_int_distribution<size_t> pick(0, points_m.size() - 1);
  std::optional<Plane> best;
  int best_count = 0;
  for (int it = 0; it < kIterations; ++it) {
    const Eigen::Vector3d a = points_m[pick(rng)], b = points_m[pick(rng)], c = points_m[pick(rng)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-9) continue;
    n.normalize();
    if (n.dot(prior) < 0) n = -n;
    if (n.dot(prior) < kMaxFloorAngleCos) continue;
    Plane p{n, -n.dot(a)};
    if (p.normal.dot(bases) + p.d <= 0) continue;  // the bases must be above it
    const int count = CountInliers(points_m, p, nullptr);
    if (count > best_count) best_count = count, best = p;
  }
  if (!best || best_count < min_inliers) return std::nullopt;
  std::vector<int> inliers;
  CountInliers(points_m, *best, &inliers);
  const Plane refined = Refine(points_m, inliers, prior);
  UpEstimate e;
  e.up = refined.normal;
  e.source = "floor plane (" + std::to_string(inliers.size()) + " of " +
             std::to_string(points_m.size()) + " points)";
  return e;
}

}  // namespace exomap::import
