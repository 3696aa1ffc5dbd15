#pragma once
// One elevation map of the whole building from the lifelong map (paper Sec. III-C/D):
// every place cluster's crop is filtered for overhangs and projected on one shared grid;
// a merge then recomputes only the region it changed.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/terrain/elevation_map.h"
#include "core/terrain/place_clusters.h"
#include "core/terrain/terrain_options.h"

namespace exomap::core::terrain {

// Diagnostics of a build or an update.
struct ElevationBuildReport {
  int clusters_used = 0;         // clusters whose crop held points
  int64_t points_in = 0;         // points in the crops (a point in two crops counts twice)
  int64_t points_kept = 0;       // of those, kept by the overhang filter
  int64_t cells_written = 0;     // cells whose elevation/traversability were recomputed
  double seconds = 0;            // wall time
};

// Builds the merged elevation map from the lifelong map's points (e.g. occupied voxel
// centres). Each cluster's crop is overhang-filtered and averaged per cell on one grid
// (aligned to multiples of options.cell, covering every cluster's bounds that holds
// points). Where several clusters see a cell, their cell means within options.height_gap
// of the lowest one are averaged (weighted by point count), higher ones dropped. A cell
// whose kept points rise more than options.obstacle_height from their lowest (a vertical
// face on its ground) takes their top instead of their mean, so it is an obstacle and no
// step. With no clusters, the whole cloud is one crop. Traversability is computed on the
// merged grid.
ElevationMap BuildMergedElevationMap(const std::vector<Eigen::Vector3f>& points,
                                     const std::vector<PlaceCluster>& clusters,
                                     const TerrainOptions& options,
                                     ElevationBuildReport* report = nullptr);

// Recomputes `map` where a merge changed it: `changed` bounds (x-y used) where the
// lifelong map's points or the clusters differ from the ones `map` was built from;
// `points` and `clusters` are the new ones. Afterwards every cell equals what
// BuildMergedElevationMap(points, clusters, options) gives for it (the grid grows, on the
// same lattice, when the changed region reaches outside it; cells outside the old grid and
// outside the region stay unknown). An empty `changed` box leaves `map` as it is.
void UpdateElevationRegion(ElevationMap& map, const std::vector<Eigen::Vector3f>& points,
                           const Eigen::AlignedBox3d& changed,
                           const std::vector<PlaceCluster>& clusters,
                           const TerrainOptions& options,
                           ElevationBuildReport* report = nullptr);

// Returns a copy of `map` on `grid` (same lattice and resolution); cells outside the old
// grid are unknown. Used to grow a map.
ElevationMap ResampleToGrid(const ElevationMap& map, const GridGeometry& grid);

}  // namespace exomap::core::terrain
