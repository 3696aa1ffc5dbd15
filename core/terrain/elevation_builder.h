#pragma once
// Elevation (mean ground z per cell, Jelavic et al.) and traversability (paper eq. for t_i)
// on one grid.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/terrain/elevation_map.h"
#include "core/terrain/terrain_options.h"

namespace exomap::core::terrain {

// A grid of cell size options.cell whose origin lies on multiples of the cell size and
// which covers the x-y extent of `box` (at least one cell). Grids made this way share
// one lattice, so their cells line up.
GridGeometry AlignedGridCovering(const Eigen::AlignedBox2d& box, double cell);

// Elevation = mean z of the points falling in each cell of `grid` (points outside are
// ignored); cells without points stay unknown (NaN). Traversability is left unknown.
ElevationMap BuildElevationMap(const std::vector<Eigen::Vector3f>& ground_points,
                               const GridGeometry& grid);

// Fills map.traversability: a known cell more than options.obstacle_height above the
// lowest known cell within options.stride is an obstacle, t_i = 0. For every other known
// cell i, h_max = max |h_j - h_i| over the known non-obstacle cells j whose centres lie
// within options.stride of i's centre, and t_i = 1 - min(h_max / options.max_step, 1).
// Unknown cells stay unknown (NaN) and never count as neighbours.
void ComputeTraversability(ElevationMap& map, const TerrainOptions& options);

// As ComputeTraversability, but only writes the cells of [col0, col1) x [row0, row1)
// (clipped to the grid); neighbours outside that range are still read.
void ComputeTraversabilityInWindow(ElevationMap& map, const TerrainOptions& options, int col0,
                                   int row0, int col1, int row1);

}  // namespace exomap::core::terrain
