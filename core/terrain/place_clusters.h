#pragma once
// Place clusters (paper Sec. III-C): spatially adjacent merged vertices that share a place
// label, and the 3D bounding volume used to crop the lifelong map for each of them.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "core/merge/map_state.h"
#include "core/terrain/terrain_options.h"

namespace exomap::core::terrain {

struct PlaceCluster {
  std::string label;                     // shared place label ("" for unlabelled vertices)
  std::vector<core::MapVertexKey> vertices;  // sorted
  Eigen::AlignedBox3d bounds;            // crop volume in the map frame 
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // mean vertex position
};

// A labelled cluster as queries use it (goal_label): where its vertices are.
struct LabelledPlace {
  std::string label;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // of its vertices, map frame
  std::vector<Eigen::Vector3d> vertex_positions;       // map frame
};

// Groups the vertices of `state.poses` by label (a vertex missing from `labels` counts as
// unlabelled, "") and, within a label, links vertices closer than
// options.cluster_link_distance; every connected group is one cluster. A cluster's bounds
// are the union of its vertices' submap boxes from `submap_bounds` (map frame); a vertex
// without one contributes a cube of half-side options.crop_margin around it. Deterministic:
// clusters are ordered by (label, first vertex).
std::vector<PlaceCluster> ClusterVerticesByLabel(
    const core::MapState& state, const std::map<core::MapVertexKey, std::string>& labels,
    const TerrainOptions& options,
    const std::map<core::MapVertexKey, Eigen::AlignedBox3d>& submap_bounds = {});

// Returns the points inside the cluster's bounds (boundary included), in input order.
std::vector<Eigen::Vector3f> CropToCluster(const std::vector<Eigen::Vector3f>& points,
                                           const PlaceCluster& cluster);

// Returns the points inside `box` (boundary included), in input order.
std::vector<Eigen::Vector3f> CropToBox(const std::vector<Eigen::Vector3f>& points,
                                       const Eigen::AlignedBox3d& box);

}  // namespace exomap::core::terrain
