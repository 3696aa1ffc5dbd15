#include "server/map_layers.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

#include "core/terrain/elevation_serialization.h"
#include "core/terrain/merged_elevation.h"
#include "storage/blob_codec.h"

namespace exomap::server {
namespace {

namespace change = core::change;
namespace planning = core::planning;
namespace terrain = core::terrain;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

bool InMapFrame(const core::MapState& state, const std::string& session_id) {
  return state.disconnected.count(session_id) == 0;
}

// The state's poses of one session, by vertex id.
std::map<int64_t, core::Pose> SessionPoses(const core::MapState& state, const std::string& id) {
  std::map<int64_t, core::Pose> poses;
  for (auto it = state.poses.lower_bound({id, INT64_MIN});
       it != state.poses.end() && it->first.first == id; ++it) {
    poses.emplace(it->first.second, it->second);
  }
  return poses;
}

// Every vertex label of the sessions in the map frame.
core::StatusOr<std::map<core::MapVertexKey, std::string>> LoadLabels(
    core::SessionStore& store, const core::MapState& state) {
  std::map<core::MapVertexKey, std::string> labels;
  for (const std::string& id : state.sessions) {
    if (!InMapFrame(state, id)) continue;
    core::StatusOr<core::SessionHeader> header = store.GetSessionHeader(id);
    if (!header.ok()) return header.status();
    for (const core::Vertex& v : header->vertices) labels[{id, v.id}] = v.label;
  }
  return labels;
}

// The state without the sessions that are not in the map frame.
core::MapState MapFrameOnly(const core::MapState& state) {
  core::MapState only = state;
  for (auto it = only.poses.begin(); it != only.poses.end();) {
    it = InMapFrame(state, it->first.first) ? std::next(it) : only.poses.erase(it);
  }
  return only;
}

std::vector<LabelledPlace> PlacesOf(const std::vector<terrain::PlaceCluster>& clusters,
                                    const core::MapState& state) {
  std::vector<LabelledPlace> places;
  for (const terrain::PlaceCluster& c : clusters) {
    if (c.label.empty()) continue;
    LabelledPlace place;
    place.label = c.label;
    place.centroid = c.centroid;
    for (const core::MapVertexKey& key : c.vertices) {
      place.vertex_positions.push_back(state.poses.at(key).translation);
    }
    places.push_back(std::move(place));
  }
  return places;
}

core::StatusOr<std::vector<terrain::PlaceCluster>> ClustersOf(core::SessionStore& store,
                                                             const core::MapState& state,
                                                             const MapLayerOptions& options) {
  core::StatusOr<std::map<core::MapVertexKey, std::string>> labels = LoadLabels(store, state);
  if (!labels.ok()) return labels.status();
  return terrain::ClusterVerticesByLabel(MapFrameOnly(state), *labels, options.terrain);
}

// The x-y box a tree covers, grown by `margin`.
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

// The elevation map of `lifelong`: updated from `previous` inside `changed` when given,
// built anew otherwise.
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

// Each map-frame session's trajectory (x-y of its vertices in id order).
std::vector<std::vector<Eigen::Vector2d>> WalkedLines(const core::MapState& state) {
  std::vector<std::vector<Eigen::Vector2d>> lines;
  for (const std::string& id : state.sessions) {
    if (!InMapFrame(state, id)) continue;
    std::vector<Eigen::Vector2d>& line = lines.emplace_back();
    for (const auto& [vertex, pose] : SessionPoses(state, id)) line.push_back(pose.translation.head<2>());
  }
  return lines;
}

// How far from a walked trajectory unobserved floor counts as walkable: the body's
// circumscribed radius and a cell, so that the footprint fits along the walked line at
// any heading (a band only as wide as the footprint would admit just its centre line).
double WalkedRadius(const planning::PlannerOptions& options, double cell) {
  return options.CircumRadius() + cell;
}

// The cells the body's centre may stand on: terrain, body column, and where it walked.
planning::NavigationGrid NavigationFor(const terrain::ElevationMap& elevation,
                                       const octomap::OcTree& lifelong, const core::MapState& state,
                                       const planning::PlannerOptions& options) {
  planning::NavigationGrid nav = planning::BuildNavigationGrid(elevation, &lifelong, options);
  planning::MarkWalkedCells(nav, elevation, WalkedLines(state),
                            WalkedRadius(options, elevation.grid.resolution));
  return nav;
}

// The roadmap over `elevation`: the previous one repaired inside `regions` when it lies on
// the same grid, built anew otherwise.
core::StatusOr<std::shared_ptr<const planning::Roadmap>> ComputeRoadmap(
    const terrain::ElevationMap& elevation, const octomap::OcTree& lifelong,
    const core::MapState& state, const planning::Roadmap* previous, const std::vector<planning::Region>& regions,
    const planning::PlannerOptions& options, bool* repaired) {
  *repaired = false;
  if (elevation.grid.cell_count() == 0) return std::shared_ptr<const planning::Roadmap>();
  const bool same_grid = previous != nullptr && previous->grid().grid == elevation.grid;
  core::StatusOr<std::unique_ptr<planning::Roadmap>> roadmap = [&] {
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

core::StatusOr<std::shared_ptr<const octomap::OcTree>> LoadTreeBlob(core::MapStore& maps,
                                                                    int64_t version,
                                                                    const char* name) {
  core::StatusOr<std::string> bytes = maps.GetVersionBlob(version, name);
  if (bytes.status().code() == core::StatusCode::kNotFound) {
    return std::shared_ptr<const octomap::OcTree>();
  }
  if (!bytes.ok()) return bytes.status();
  core::StatusOr<std::unique_ptr<octomap::OcTree>> tree = change::DeserializeOctree(*bytes);
  if (!tree.ok()) {
    return core::DataLoss(std::string("map version ") + std::to_string(version) + " blob " +
                          name + ": " + tree.status().message());
  }
  return std::shared_ptr<const octomap::OcTree>(std::move(tree).value());
}

}  // namespace

void MapLayerBuilder::Reset(MapLayers layers) {
  head_ = std::move(layers);
  session_octrees_.clear();
}

core::StatusOr<std::shared_ptr<const octomap::OcTree>> MapLayerBuilder::SessionOctree(
    core::SessionStore& store, const core::MapState& state, const std::string& session_id) {
  std::map<int64_t, core::Pose> poses = SessionPoses(state, session_id);
  auto cached = session_octrees_.find(session_id);
  if (cached != session_octrees_.end() && cached->second.poses == poses) return cached->second.tree;

  core::StatusOr<core::SessionHeader> header = store.GetSessionHeader(session_id);
  if (!header.ok()) return header.status();
  std::vector<change::PlacedScan> scans;
  for (const auto& [vertex_id, pose] : poses) {
    auto blob = store.GetBlob(session_id, vertex_id, core::BlobKind::kCloud);
    if (blob.status().code() == core::StatusCode::kNotFound) continue;  // no submap
    if (!blob.ok()) return blob.status();
    core::StatusOr<std::vector<Eigen::Vector3f>> cloud = storage::DecodeCloudBlob(**blob);
    if (!cloud.ok()) return cloud.status();
    scans.push_back(change::PlaceKeyframeScan(pose, header->camera.T_base_camera, *cloud));
  }
  core::StatusOr<std::unique_ptr<octomap::OcTree>> tree =
      change::BuildSessionOctree(scans, options_.octree);
  if (!tree.ok()) return tree.status();
  std::vector<Eigen::Vector3d> walked;
  for (const auto& [vertex_id, pose] : poses) walked.push_back(pose.translation);
  change::CarveWalkedVolume(**tree, walked, options_.carving);
  std::shared_ptr<const octomap::OcTree> shared(std::move(tree).value());
  session_octrees_[session_id] = {std::move(poses), shared};
  return shared;
}

core::StatusOr<MapLayers> MapLayerBuilder::Compute(core::SessionStore& store,
                                                   const core::MapState& head,
                                                   const core::MapState& next,
                                                   const std::string& session_id,
                                                   LayerUpdateReport* report) {
  LayerUpdateReport local;
  LayerUpdateReport& r = report ? *report : local;
  MapLayers layers = head_;
  layers.version = next.version;
  layers.removed.reset();
  layers.added.reset();

  core::StatusOr<std::vector<terrain::PlaceCluster>> clusters = ClustersOf(store, next, options_);
  if (!clusters.ok()) return clusters.status();
  layers.places = PlacesOf(*clusters, next);
  if (!InMapFrame(next, session_id)) return layers;  // disconnected: the map is unchanged

  // Earlier sessions that moved, or that this merge linked to the map, are re-folded.
  for (const std::string& id : change::SessionsMoved(head, next, options_.move_tolerance)) {
    if (InMapFrame(next, id)) r.moved.push_back(id);
  }
  for (const std::string& id : next.sessions) {
    if (id != session_id && InMapFrame(next, id) && !InMapFrame(head, id)) r.moved.push_back(id);
  }
  r.replayed = !r.moved.empty() || (head_.lifelong == nullptr && head.version > 0);

  Clock::time_point start = Clock::now();
  std::vector<std::shared_ptr<const octomap::OcTree>> trees;
  for (const std::string& id : next.sessions) {
    if (!InMapFrame(next, id) || (!r.replayed && id != session_id)) continue;
    core::StatusOr<std::shared_ptr<const octomap::OcTree>> tree = SessionOctree(store, next, id);
    if (!tree.ok()) return tree.status();
    trees.push_back(*tree);
  }
  r.seconds_octree = SecondsSince(start);

  start = Clock::now();
  core::StatusOr<change::ChangeResult> changes = [&]() -> core::StatusOr<change::ChangeResult> {
    if (!r.replayed) return change::DetectChanges(head_.lifelong.get(), *trees.back(), options_.change);
    std::vector<const octomap::OcTree*> raw;
    for (const auto& t : trees) raw.push_back(t.get());
    return change::ReplayLifelong(nullptr, raw, options_.change);
  }();
  if (!changes.ok()) return changes.status();
  r.seconds_change = SecondsSince(start);
  r.removed_voxels = changes->counts.removed;
  r.added_voxels = changes->counts.added;
  layers.lifelong = std::move(changes->lifelong);
  layers.removed = std::move(changes->removed);
  layers.added = std::move(changes->added);

  // Cells within a stride of what the new session observed may change.
  start = Clock::now();
  const double margin = options_.terrain.stride + options_.planner.CircumRadius();
  const bool incremental = !r.replayed && head_.elevation != nullptr;
  Eigen::AlignedBox3d changed = TreeBox(*trees.back(), margin);
  if (incremental) r.changed_regions.push_back(TreeRegion(*trees.back(), margin));
  layers.elevation = ComputeElevation(*layers.lifelong, *clusters, head_.elevation.get(),
                                      incremental ? &changed : nullptr, options_.terrain);
  r.seconds_terrain = SecondsSince(start);

  start = Clock::now();
  core::StatusOr<std::shared_ptr<const planning::Roadmap>> roadmap =
      ComputeRoadmap(*layers.elevation, *layers.lifelong, next, head_.roadmap.get(), r.changed_regions,
                     options_.planner, &r.roadmap_repaired);
  if (roadmap.ok()) {
    layers.roadmap = std::move(roadmap).value();
  } else {
    // A map with no room for the body (a first short walk) is still a map: PlanPath says so.
    spdlog::warn("map version {} has no roadmap: {}", next.version, roadmap.status().message());
    layers.roadmap.reset();
  }
  r.seconds_roadmap = SecondsSince(start);
  return layers;
}

std::map<std::string, std::string> LayerBlobs(const MapLayers& layers) {
  std::map<std::string, std::string> blobs;
  if (layers.lifelong) blobs[core::kLifelongOctreeBlob] = change::SerializeOctree(*layers.lifelong);
  if (layers.removed) blobs[core::kRemovedOctreeBlob] = change::SerializeOctree(*layers.removed);
  if (layers.added) blobs[core::kAddedOctreeBlob] = change::SerializeOctree(*layers.added);
  if (layers.elevation) blobs[core::kElevationBlob] = terrain::SerializeElevationMap(*layers.elevation);
  if (layers.roadmap) blobs[core::kRoadmapBlob] = layers.roadmap->Serialize();
  return blobs;
}

core::StatusOr<MapLayers> LoadLayers(core::MapStore& maps, core::SessionStore& store,
                                     const core::MapState& state, const MapLayerOptions& options) {
  MapLayers layers;
  layers.version = state.version;
  if (state.version == 0) return layers;
  auto lifelong = LoadTreeBlob(maps, state.version, core::kLifelongOctreeBlob);
  if (!lifelong.ok()) return lifelong.status();
  layers.lifelong = *lifelong;
  auto removed = LoadTreeBlob(maps, state.version, core::kRemovedOctreeBlob);
  if (!removed.ok()) return removed.status();
  layers.removed = *removed;
  auto added = LoadTreeBlob(maps, state.version, core::kAddedOctreeBlob);
  if (!added.ok()) return added.status();
  layers.added = *added;

  core::StatusOr<std::string> elevation_bytes = maps.GetVersionBlob(state.version, core::kElevationBlob);
  if (elevation_bytes.ok()) {
    core::StatusOr<terrain::ElevationMap> elevation =
        terrain::DeserializeElevationMap(*elevation_bytes);
    if (!elevation.ok()) return elevation.status();
    layers.elevation = std::make_shared<terrain::ElevationMap>(std::move(elevation).value());
  } else if (elevation_bytes.status().code() != core::StatusCode::kNotFound) {
    return elevation_bytes.status();
  }

  core::StatusOr<std::string> roadmap_bytes = maps.GetVersionBlob(state.version, core::kRoadmapBlob);
  if (roadmap_bytes.ok() && layers.elevation && layers.lifelong) {
    planning::NavigationGrid nav =
        NavigationFor(*layers.elevation, *layers.lifelong, state, options.planner);
    auto roadmap = planning::Roadmap::Deserialize(*roadmap_bytes, std::move(nav),
                                                  layers.elevation.get(), options.planner);
    if (!roadmap.ok()) return roadmap.status();
    layers.roadmap = std::shared_ptr<const planning::Roadmap>(std::move(roadmap).value());
  } else if (!roadmap_bytes.ok() && roadmap_bytes.status().code() != core::StatusCode::kNotFound) {
    return roadmap_bytes.status();
  }

  core::StatusOr<std::vector<terrain::PlaceCluster>> clusters = ClustersOf(store, state, options);
  if (!clusters.ok()) return clusters.status();
  layers.places = PlacesOf(*clusters, state);
  return layers;
}

std::shared_ptr<const MapSnapshot> MakeSnapshot(const core::MapState& state,
                                                const MapLayers& layers) {
  auto snapshot = std::make_shared<MapSnapshot>();
  snapshot->version = state.version;
  snapshot->state = state;
  snapshot->lifelong = layers.lifelong;
  snapshot->elevation = layers.elevation;
  snapshot->roadmap = layers.roadmap;
  snapshot->places = layers.places;
  return snapshot;
}

}  // namespace exomap::server
