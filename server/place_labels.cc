#include "server/place_labels.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace exomap::server {
namespace {

// The label of the place vertex nearest p within max_distance, or null.
const std::string* LabelNear(const std::vector<LabelledPlace>& places, const Eigen::Vector2d& p,
                             double max_distance) {
  const std::string* best = nullptr;
  double best_d2 = max_distance * max_distance;
  for (const LabelledPlace& place : places) {
    if (place.label.empty()) continue;
    for (const Eigen::Vector3d& v : place.vertex_positions) {
      const double d2 = (v.head<2>() - p).squaredNorm();
      if (d2 <= best_d2) {
        best_d2 = d2;
        best = &place.label;
      }
    }
  }
  return best;
}

// Points every `step` metres along the polyline, both ends included.
std::vector<Eigen::Vector2d> Sample(const std::vector<Eigen::Vector2d>& path, double step) {
  std::vector<Eigen::Vector2d> samples;
  if (path.empty()) return samples;
  samples.push_back(path.front());
  for (size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d d = path[i] - path[i - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / step)));
    for (int k = 1; k <= n; ++k) samples.push_back(path[i - 1] + d * (static_cast<double>(k) / n));
  }
  return samples;
}

}  // namespace

const LabelledPlace* NearestPlaceWithLabel(const std::vector<LabelledPlace>& places,
                                           const std::string& label, const Eigen::Vector2d& from) {
  const LabelledPlace* best = nullptr;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (const LabelledPlace& place : places) {
    if (place.label != label) continue;
    const double d2 = (place.centroid.head<2>() - from).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = &place;
    }
  }
  return best;
}

std::vector<std::string> KnownLabels(const std::vector<LabelledPlace>& places) {
  std::set<std::string> labels;
  for (const LabelledPlace& place : places) {
    if (!place.label.empty()) labels.insert(place.label);
  }
  return {labels.begin(), labels.end()};
}

std::vector<std::string> PlacesAlongPath(const std::vector<LabelledPlace>& places,
                                         const std::vector<Eigen::Vector2d>& path,
                                         double max_distance, double step) {
  std::vector<std::string> passed;
  for (const Eigen::Vector2d& p : Sample(path, step)) {
    const std::string* label = LabelNear(places, p, max_distance);
    if (label && (passed.empty() || passed.back() != *label)) passed.push_back(*label);
  }
  return passed;
}

}  // namespace exomap::server
