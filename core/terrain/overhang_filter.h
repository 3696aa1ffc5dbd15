#pragma once
// The coarse-to-fine overhang filter (paper Sec. III-C): removes points that hang above
// walkable ground (ceilings, table tops, door frames) so they leave no false heights.

#include <Eigen/Core>
#include <vector>

#include "core/terrain/terrain_options.h"

namespace exomap::core::terrain {

// For each resolution of options.overhang_resolutions in turn (coarse to fine), bins the
// surviving points into x-y cells aligned to multiples of the resolution, splits each
// cell's points into height clusters (sorted z, a new cluster wherever consecutive z differ
// by more than options.height_gap) and keeps only the lowest cluster. Returns the
// survivors in input order. The result for a point depends only on points within
// OverhangInfluenceRadius(options) of it in x-y.
std::vector<Eigen::Vector3f> FilterOverhangs(const std::vector<Eigen::Vector3f>& points,
                                             const TerrainOptions& options);

// The x-y distance beyond which points cannot change each other's fate in FilterOverhangs.
double OverhangInfluenceRadius(const TerrainOptions& options);

}  // namespace exomap::core::terrain
