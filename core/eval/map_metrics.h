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
  size_t points = 0;                // map points evaluated
  size_t outside_ground_truth = 0;  // map points left out: beyond the ground truth's extent
  double mean = 0, median = 0, max = 0, p90 = 0;
};

// Which map points are scored.
struct MapEvalOptions {
  // A ground-truth scan covers part of the world (the simulator's world.ply: the walked
  // area and a margin), while the map reaches as far as the sensor did. Map points outside
  // the ground truth's bounding box grown by crop_margin have nothing to be scored against
  // and are left out (counted); a negative margin scores every point.
  double crop_margin = 0.05;  // metres
};

// Distances from each map point to its nearest ground-truth point. InvalidArgument when
// either cloud is empty or no map point lies within the ground truth's extent.
StatusOr<MapQuality> EvaluateMap(const std::vector<Eigen::Vector3f>& map_points,
                                 const std::vector<Eigen::Vector3f>& ground_truth,
                                 const MapEvalOptions& options = {});

// The q-quantile (0..1) of values by linear interpolation between order statistics; NaN
// when empty. Sorts `values`.
double Quantile(std::vector<double>& values, double q);

}  // namespace exomap::core
