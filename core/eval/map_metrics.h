#pragma once
// Mapping quality against a ground-truth scan, as in the paper's Table III: for every map
// point, the distance to the nearest ground-truth point; reported as mean, median, max and
// 90th percentile.

#include <Eigen/Core>
#include <vector>

#include "core/common/status.h"

namespace exomap::core {

// Point-to-point distance statistics, metres.
struct MapQuality {
  size_t points = 0;  // map points evaluated
  double mean = 0, median = 0, max = 0, p90 = 0;
};

// Distances from each map point to its nearest ground-truth point. InvalidArgument when
// either cloud is empty.
StatusOr<MapQuality> EvaluateMap(const std::vector<Eigen::Vector3f>& map_points,
                                 const std::vector<Eigen::Vector3f>& ground_truth);

// The q-quantile (0..1) of values by linear interpolation between order statistics; NaN
// when empty. Sorts `values`.
double Quantile(std::vector<double>& values, double q);

}  // namespace exomap::core
