#include "core/eval/point_index.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace exomap::core {

PointIndex::PointIndex(std::vector<Eigen::Vector3f> points) : points_(std::move(points)) {
  Build(0, static_cast<int>(points_.size()), 0);
}

// Median split on axis depth % 3; the median sits at (begin + end) / 2.
void PointIndex::Build(int begin, int end, int depth) {
  if (end - begin <= 1) return;
  const int mid = (begin + end) / 2;
  const int axis = depth % 3;
  std::nth_element(
      points_.begin() + begin, points_.begin() + mid, points_.begin() + end,
      [axis](const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return a[axis] < b[axis]; });
  Build(begin, mid, depth + 1);
  Build(mid + 1, end, depth + 1);
}

void PointIndex::Nearest(int begin, int end, int depth, const Eigen::Vector3f& q,
                         float* best_sq, int* best) const {
  if (begin >= end) return;
  const int mid = (begin + end) / 2;
  const Eigen::Vector3f& p = points_[mid];
  const float d_sq = (p - q).squaredNorm();
  if (d_sq < *best_sq) {
    *best_sq = d_sq;
    if (best) *best = mid;
  }
  const int axis = depth % 3;
  const float diff = q[axis] - p[axis];
  const bool left_first = diff < 0;
  if (left_first) {
    Nearest(begin, mid, depth + 1, q, best_sq, best);
  } else {
    Nearest(mid + 1, end, depth + 1, q, best_sq, best);
  }
  if (diff * diff < *best_sq) {
    if (left_first) {
      Nearest(mid + 1, end, depth + 1, q, best_sq, best);
    } else {
      Nearest(begin, mid, depth + 1, q, best_sq, best);
    }
  }
}

double PointIndex::NearestDistance(const Eigen::Vector3f& q) const {
  float best_sq = std::numeric_limits<float>::infinity();
  Nearest(0, static_cast<int>(points_.size()), 0, q, &best_sq);
  return std::sqrt(static_cast<double>(best_sq));
}

const Eigen::Vector3f* PointIndex::NearestPoint(const Eigen::Vector3f& q) const {
  float best_sq = std::numeric_limits<float>::infinity();
  int best = -1;
  Nearest(0, static_cast<int>(points_.size()), 0, q, &best_sq, &best);
  return best < 0 ? nullptr : &points_[best];
}

bool PointIndex::AnyWithin(const Eigen::Vector3f& q, double radius) const {
  float best_sq = static_cast<float>(radius * radius) * (1 + 1e-6f);
  const float limit = best_sq;
  Nearest(0, static_cast<int>(points_.size()), 0, q, &best_sq);
  return best_sq < limit;
}

}  // namespace exomap::core
