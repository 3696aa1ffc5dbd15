#pragma once
// Nearest-neighbour look-ups in a fixed 3-D point cloud (a kd-tree), for the map and change
// metrics.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace exomap::core {

// A kd-tree over a copy of the points; immutable once built, safe to query concurrently.
class PointIndex {
 public:
  explicit PointIndex(std::vector<Eigen::Vector3f> points);

  // Distance from q to the nearest indexed point; +infinity when the index is empty.
  double NearestDistance(const Eigen::Vector3f& q) const;
  // The nearest indexed point to q; null when the index is empty.
  const Eigen::Vector3f* NearestPoint(const Eigen::Vector3f& q) const;
  // True when some indexed point lies within `radius` of q.
  bool AnyWithin(const Eigen::Vector3f& q, double radius) const;
  size_t size() const { return points_.size(); }

 private:
  void Build(int begin, int end, int depth);
  // Lowers *best_sq to the nearest squared distance in [begin, end) and, when `best` is not
  // null, sets *best to that point's index.
  void Nearest(int begin, int end, int depth, const Eigen::Vector3f& q, float* best_sq,
               int* best = nullptr) const;

  std::vector<Eigen::Vector3f> points_;  // reordered into kd-tree order (median at the middle)
};

}  // namespace exomap::core
