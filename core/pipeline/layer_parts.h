#pragma once
// The pieces MapLayerBuilder and LoadLayers share: a state's sessions and poses, places
// from labels, and terrain and roadmap from a lifelong octree. Internal to core/pipeline.

#include <octomap/OcTree.h>

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/merge/map_state.h"
#include "core/planning/navigation_grid.h"
#include "core/planning/planner_options.h"
#include "core/planning/roadmap.h"
#include "core/store/session_store.h"
#include "core/terrain/elevation_map.h"
#include "core/terrain/place_clusters.h"
#include "core/terrain/terrain_options.h"

namespace exomap::core::pipeline {

// Whether a merged session is linked to the map frame (not disconnected).
bool InMapFrame(const MapState& state, const std::string& session_id);

// The map-frame sessions of `state`, in merge order.
std::vector<std::string> MapFrameSessions(const MapState& state);

// The state's poses of one session, by vertex id.
std::map<int64_t, Pose> SessionPoses(const MapState& state, const std::string& id);

// How far one session's vertices moved between two states: the largest translation +
// angle × lever_arm over the vertices both hold.
double Displacement(const MapState& before, const MapState& after, const std::string& id,
                    double lever_arm);

// A digest of the poses (bit for bit) of the listed sessions; 0 for none.
uint64_t PoseDigest(const MapState& state, const std::vector<std::string>& ids);

// The labelled place clusters of the map-frame sessions and the places queries use.
StatusOr<std::vector<terrain::PlaceCluster>> ClustersOf(SessionStore& store, const MapState& state,
                                                        const terrain::TerrainOptions& options);
std::vector<terrain::LabelledPlace> PlacesOf(const std::vector<terrain::PlaceCluster>& clusters,
                                             const MapState& state);

// The x-y box, or the box, a tree covers, grown by `margin`.
planning::Region TreeRegion(const octomap::OcTree& tree, double margin);
Eigen::AlignedBox3d TreeBox(const octomap::OcTree& tree, double margin);

// The elevation map of `lifelong`: updated from `previous` inside `changed` when both are
// given, built anew otherwise.
std::shared_ptr<const terrain::ElevationMap> ComputeElevation(
    const octomap::OcTree& lifelong, const std::vector<terrain::PlaceCluster>& clusters,
    const terrain::ElevationMap* previous, const Eigen::AlignedBox3d* changed,
    const terrain::TerrainOptions& options);

// The cells the body's centre may stand on: terrain, body column, and where it walked.
planning::NavigationGrid NavigationFor(const terrain::ElevationMap& elevation,
                                       const octomap::OcTree& lifelong, const MapState& state,
                                       const planning::PlannerOptions& options);

// The roadmap over `elevation`: the previous one repaired inside `regions` when it lies on
// the same grid and regions are given, built anew otherwise. Null for an empty grid.
StatusOr<std::shared_ptr<const planning::Roadmap>> ComputeRoadmap(
    const terrain::ElevationMap& elevation, const octomap::OcTree& lifelong, const MapState& state,
    const planning::Roadmap* previous, const std::vector<planning::Region>& regions,
    const planning::PlannerOptions& options, bool* repaired);

}  // namespace exomap::core::pipeline
