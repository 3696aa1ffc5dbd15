#include "core/eval/map_metrics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "core/eval/point_index.h"

namespace exomap::core {

double Quantile(std::vector<double>& values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

StatusOr<MapQuality> EvaluateMap(const std::vector<Eigen::Vector3f>& map_points,
                                 const std::vector<Eigen::Vector3f>& ground_truth,
                                 const MapEvalOptions& options) {
  if (map_points.empty()) return InvalidArgument("the map has no points");
  if (ground_truth.empty()) return InvalidArgument("the ground truth has no points");
  Eigen::AlignedBox3f extent;
  for (const auto& g : ground_truth) extent.extend(g);
  const Eigen::Vector3f margin = Eigen::Vector3f::Constant(static_cast<float>(options.crop_margin));
  extent = Eigen::AlignedBox3f(extent.min() - margin, extent.max() + margin);
  const PointIndex index(ground_truth);
  std::vector<double> distances;
  distances.reserve(map_points.size());
  MapQuality quality;
  for (const auto& p : map_points) {
    if (options.crop_margin >= 0 && !extent.contains(p)) {
      ++quality.outside_ground_truth;
      continue;
    }
    distances.push_back(index.NearestDistance(p));
  }
  if (distances.empty())
    return InvalidArgument("none of the map's " + std::to_string(map_points.size()) +
                           " points lies within the ground truth's extent: are they in one frame?");
  quality.points = distances.size();
  quality.mean = std::accumulate(distances.begin(), distances.end(), 0.0) /
                 static_cast<double>(distances.size());
  quality.max = *std::max_element(distances.begin(), distances.end());
  quality.median = Quantile(distances, 0.5);
  quality.p90 = Quantile(distances, 0.9);
  return quality;
}

}  // namespace exomap::core
