#pragma once
// The layers a merge adds beyond poses (DESIGN.md stages 5–7): the new session's octree
// differenced against the lifelong octree (removed, added, updated lifelong map), the merged
// elevation map and the roadmap, each computed from the previous version's layers and
// recomputed only where the merge changed the map. Also loads a committed version's layers
// from its blobs (daemon start, rollback).

#include <octomap/OcTree.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/change/body_carving.h"
#include "core/change/change_detection.h"
#include "core/planning/navigation_grid.h"
#include "core/planning/planner_options.h"
#include "core/planning/roadmap.h"
#include "core/store/map_store.h"
#include "core/store/session_store.h"
#include "core/terrain/elevation_map.h"
#include "core/terrain/place_clusters.h"
#include "core/terrain/terrain_options.h"
#include "server/map_view.h"

namespace exomap::server {

struct MapLayerOptions {
  core::change::OctreeOptions octree;
  core::change::BodyCarving carving;  // the walker's swept body is free space
  core::change::ChangeOptions change;
  core::change::MoveTolerance move_tolerance;
  core::terrain::TerrainOptions terrain;
  core::planning::PlannerOptions planner;
};

// One version's layers. Pointers are null before the first merge (or for a version
// committed before the layers existed).
struct MapLayers {
  int64_t version = 0;
  std::shared_ptr<const octomap::OcTree> lifelong;
  std::shared_ptr<const octomap::OcTree> removed;  // this version's merge only
  std::shared_ptr<const octomap::OcTree> added;
  std::shared_ptr<const core::terrain::ElevationMap> elevation;
  std::shared_ptr<const core::planning::Roadmap> roadmap;
  std::vector<LabelledPlace> places;
};

// What one merge's layer update did, for logs and benchmarks.
struct LayerUpdateReport {
  bool replayed = false;              // earlier sessions moved: lifelong map re-folded
  std::vector<std::string> moved;     // the sessions that moved beyond the tolerance
  size_t removed_voxels = 0, added_voxels = 0;
  bool roadmap_repaired = false;      // false: built anew
  double seconds_octree = 0, seconds_change = 0, seconds_terrain = 0, seconds_roadmap = 0;
  // x-y boxes where cells may have changed (empty: everything).
  std::vector<core::planning::Region> changed_regions;
};

// Keeps the head version's layers and the octrees of the merged sessions (built from their
// current poses) between merges. Not thread-safe: the merge worker owns it.
class MapLayerBuilder {
 public:
  explicit MapLayerBuilder(MapLayerOptions options = {}) : options_(std::move(options)) {}

  // Makes `layers` the head's (after loading them from the store) and forgets cached
  // session octrees (their poses may differ in this version).
  void Reset(MapLayers layers);

  // The layers of `next`, the state a merge of `session_id` onto the current head produced.
  // Does not change the builder; Accept does once the version is committed.
  core::StatusOr<MapLayers> Compute(core::SessionStore& store, const core::MapState& head,
                                    const core::MapState& next, const std::string& session_id,
                                    LayerUpdateReport* report);

  // Makes `layers` (from Compute) the head's.
  void Accept(MapLayers layers) { head_ = std::move(layers); }

  const MapLayers& head() const { return head_; }
  const MapLayerOptions& options() const { return options_; }

 private:
  struct CachedOctree {
    std::map<int64_t, core::Pose> poses;  // the poses it was built from
    std::shared_ptr<const octomap::OcTree> tree;
  };
  // A session's octree at its poses in `state`, from the cache when the poses match.
  core::StatusOr<std::shared_ptr<const octomap::OcTree>> SessionOctree(
      core::SessionStore& store, const core::MapState& state, const std::string& session_id);

  MapLayerOptions options_;
  MapLayers head_;
  std::map<std::string, CachedOctree> session_octrees_;
};

// The version blobs of `layers` (MapStore names); absent layers give no blob.
std::map<std::string, std::string> LayerBlobs(const MapLayers& layers);

// Loads a committed version's layers from its blobs (absent blobs give null layers) and its
// places from the sessions' labels.
core::StatusOr<MapLayers> LoadLayers(core::MapStore& maps, core::SessionStore& store,
                                     const core::MapState& state, const MapLayerOptions& options);

// The snapshot queries use for `state` with its `layers`.
std::shared_ptr<const MapSnapshot> MakeSnapshot(const core::MapState& state,
                                                const MapLayers& layers);

}  // namespace exomap::server
