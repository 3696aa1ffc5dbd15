#include "core/pipeline/layer_parts.h"

#include <algorithm>

#include "core/change/change_detection.h"
#include "core/terrain/merged_elevation.h"

namespace exomap::core::pipeline {

bool InMapFrame(const MapState& state, const std::string& session_id) {
  return state.disconnected.count(session_id) == 0;
}

std::map<int64_t, Pose> SessionPoses(const MapState& state, const std::string& id) {
  std::map<int64_t, Pose> poses;
  for (auto it = state.poses.lower_bound({id, INT64_MIN});
       it != state.poses.end() && it->first.first == id; ++it) {
    poses.emplace(it->first.second, it->second);
  }
  return poses;
}

std::vector<std::string> MapFrameSessions(const MapState& state) {
  std::vector<std::string> ids;
  for (const std::string& id : state.sessions) {
    if (InMapFrame(state, id)) ids.push_back(id);
  }
  return ids;
}

double Displacement(const MapState& before, const MapState& after, const std::string& id,
                    double lever_arm) {
  double worst = 0;
  const std::map<int64_t, Pose> old_poses = SessionPoses(before, id);
  for (const auto& [vertex, pose] : SessionPoses(after, id)) {
    auto old = old_poses.find(vertex);
    if (old == old_poses.end()) continue;
    const double shift = (pose.translation - old->second.translation).norm();
    worst =
        std::max(worst, shift + pose.rotation.angularDistance(old->second.rotation) * lever_arm);
  }
  return worst;
}

uint64_t PoseDigest(const MapState& state, const std::vector<std::string>& ids) {
  if (ids.empty()) return 0;
  uint64_t hash = 14695981039346656037ull;  // FNV-1a, 64 bits
  auto mix = [&](const void* data, size_t n) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) hash = (hash ^ bytes[i]) * 1099511628211ull;
  };
  for (const std::string& id : ids) {
    mix(id.data(), id.size() + 1);  // with its terminating zero, so ids cannot run together
    for (const auto& [vertex, pose] : SessionPoses(state, id)) {
      mix(&vertex, sizeof(vertex));
      mix(pose.translation.data(), 3 * sizeof(double));
      mix(pose.rotation.coeffs().data(), 4 * sizeof(double));
    }
  }
  return hash;
}

namespace {

// Every vertex label of the sessions in the map frame.
StatusOr<std::map<MapVertexKey, std::string>> LoadLabels(SessionStore& store,
                                                         const MapState& state) {
  std::map<MapVertexKey, std::string> labels;
  for (const std::string& id : state.sessions) {
    if (!InMapFrame(state, id)) continue;
    StatusOr<SessionHeader> header = store.GetSessionHeader(id);
    if (!header.ok()) return header.status();
    for (const Vertex& v : header->vertices) labels[{id, v.id}] = v.label;
  }
  return labels;
}

// The state without the sessions that are not in the map frame.
MapState MapFrameOnly(const MapState& state) {
  MapState only = state;
  for (auto it = only.poses.begin(); it != only.poses.end();) {
    it = InMapFrame(state, it->first.first) ? std::next(it) : only.poses.erase(it);
  }
  return only;
}

}  // namespace

std::vector<terrain::LabelledPlace> PlacesOf(const std::vector<terrain::PlaceCluster>& clusters,
                                             const MapState& state) {
  std::vector<terrain::LabelledPlace> places;
  for (const terrain::PlaceCluster& c : clusters) {
    if (c.label.empty()) continue;
    terrain::LabelledPlace place;
    place.label = c.label;
    place.centroid = c.centroid;
    for (const MapVertexKey& key : c.vertices) {
      place.vertex_positions.push_back(state.poses.at(key).translation);
    }
    places.push_back(std::move(place));
  }
  return places;
}

StatusOr<std::vector<terrain::PlaceCluster>> ClustersOf(SessionStore& store, const MapState& state,
                                                        const terrain::TerrainOptions& options) {
  StatusOr<std::map<MapVertexKey, std::string>> labels = LoadLabels(store, state);
  if (!labels.ok()) return labels.status();
  return terrain::ClusterVerticesByLabel(MapFrameOnly(state), *labels, options);
}

planning::Region TreeRegion(const octomap::OcTree& tree, double margin) {
  double x0, y0, z0, x1, y1, z1;
  tree.getMetricMin(x0, y0, z0);
  tree.getMetricMax(x1, y1, z1);
  return {{x0 - margin, y0 - margin}, {x1 + margin, y1 + margin}};
}

Eigen::AlignedBox3d TreeBox(const octomap::OcTree& tree, double margin) {
  double x0, y0, z0, x1, y1, z1;
  tree.getMetricMin(x0, y0, z0);
  tree.getMetricMax(x1, y1, z1);
  return Eigen::AlignedBox3d(Eigen::Vector3d(x0 - margin, y0 - margin, z0 - margin),
                             Eigen::Vector3d(x1 + margin, y1 + margin, z1 + margin));
}

std::shared_ptr<const terrain::ElevationMap> ComputeElevation(
    const octomap::OcTree& lifelong, const std::vector<terrain::PlaceCluster>& clusters,
    const terrain::ElevationMap* previous, const Eigen::AlignedBox3d* changed,
    const terrain::TerrainOptions& options) {
  std::vector<Eigen::Vector3f> points = change::OccupiedVoxelCenters(lifelong);
  if (previous != nullptr && changed != nullptr) {
    auto map = std::make_shared<terrain::ElevationMap>(*previous);
    terrain::UpdateElevationRegion(*map, points, *changed, clusters, options);
    return map;
  }
  return std::make_shared<terrain::ElevationMap>(
      terrain::BuildMergedElevationMap(points, clusters, options));
}

namespace {

// Each map-frame session's trajectory (x-y of its vertices in id order).
std::vector<std::vector<Eigen::Vector2d>> WalkedLines(const MapState& state) {
  std::vector<std::vector<Eigen::Vector2d>> lines;
  for (const std::string& id : state.sessions) {
    if (!InMapFrame(state, id)) continue;
    std::vector<Eigen::Vector2d>& line = lines.emplace_back();
    for (const auto& [vertex, pose] : SessionPoses(state, id))
      line.push_back(pose.translation.head<2>());
  }
  return lines;
}

// How far from a walked trajectory unobserved floor counts as walkable: the body's
// circumscribed radius and a cell, so that the footprint fits along the walked line at
// any heading (a band only as wide as the footprint would admit just its centre line).
double WalkedRadius(const planning::PlannerOptions& options, double cell) {
  return options.CircumRadius() + cell;
}

}  // namespace

planning::NavigationGrid NavigationFor(const terrain::ElevationMap& elevation,
                                       const octomap::OcTree& lifelong, const MapState& state,
                                       const planning::PlannerOptions& options) {
  planning::NavigationGrid nav = planning::BuildNavigationGrid(elevation, &lifelong, options);
  planning::MarkWalkedCells(nav, elevation, WalkedLines(state),
                            WalkedRadius(options, elevation.grid.resolution));
  return nav;
}

StatusOr<std::shared_ptr<const planning::Roadmap>> ComputeRoadmap(
    const terrain::ElevationMap& elevation, const octomap::OcTree& lifelong, const MapState& state,
    const planning::Roadmap* previous, const std::vector<planning::Region>& regions,
    const planning::PlannerOptions& options, bool* repaired) {
  *repaired = false;
  if (elevation.grid.cell_count() == 0) return std::shared_ptr<const planning::Roadmap>();
  const bool same_grid = previous != nullptr && previous->grid().grid == elevation.grid;
  StatusOr<std::unique_ptr<planning::Roadmap>> roadmap = [&] {
    if (same_grid && !regions.empty()) {
      planning::NavigationGrid nav = previous->grid();
      planning::UpdateNavigationGrid(nav, elevation, &lifelong, regions, options);
      planning::MarkWalkedCells(nav, elevation, WalkedLines(state),
                                WalkedRadius(options, elevation.grid.resolution));
      *repaired = true;
      return previous->Repaired(std::move(nav), &elevation, regions);
    }
    return planning::Roadmap::Build(NavigationFor(elevation, lifelong, state, options), &elevation,
                                    options);
  }();
  if (!roadmap.ok()) return roadmap.status();
  return std::shared_ptr<const planning::Roadmap>(std::move(roadmap).value());
}

}  // namespace exomap::core::pipeline
