#pragma once
// Export of the merged elevation map: ROS map_server / Nav2 occupancy files and a PNG
// picture of elevation and traversability with the sessions' trajectories.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/terrain/elevation_map.h"

namespace exomap::core::terrain {

// Writes DIR/NAME.pgm (P5, one pixel per cell, top row = highest y: free 254 where
// traversability >= traversable_threshold, occupied 0 below it, unknown 205) and
// DIR/NAME.yaml (image, resolution, origin [x, y, 0], negate 0, occupied_thresh 0.65,
// free_thresh 0.196, mode trinary), the format Nav2's map_server loads. Creates DIR.
core::Status WriteNav2Map(const ElevationMap& map, const std::string& dir,
                          const std::string& name, double traversable_threshold = 0.5);

// Writes a PNG: elevation (colour ramp, unknown grey) on the left, traversability (red 0
// to green 1, unknown grey) on the right, each trajectory (map-frame x-y points) drawn as
// a polyline on both, and `path` (may be empty) drawn thicker. Top row = highest y.
core::Status WriteTerrainPng(const ElevationMap& map,
                             const std::vector<std::vector<Eigen::Vector2d>>& trajectories,
                             const std::vector<Eigen::Vector2d>& path, const std::string& file);

}  // namespace exomap::core::terrain
