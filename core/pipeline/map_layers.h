#pragma once
// The layers a merge adds beyond poses: the new session's octree differenced against the
// lifelong octree (removed, added, updated lifelong map; paper eqs. 2-3), the merged
// elevation map and the roadmap, each computed from the previous version's layers and
// recomputed only where the merge changed the map. Also loads a committed version's layers
// from its blobs (daemon start, rollback).
//
// Cost flat in history. The lifelong map is the fold of DetectChanges over the map-frame
// sessions in merge order. A merge holds every session but the newest
// `active_sessions` fixed (MergeOptions::active_sessions), so the fold over those older,
// settled sessions never changes again: it is kept as a layer of its own (`settled`), and
// each merge folds at most the one session that just left the active window into it. When
// the merge moved active sessions, the lifelong map is re-folded from `settled` over the
// active sessions only, each re-placed from its stored submap by a rigid correction
// (core/pipeline/session_maps.h) instead of casting its rays again. Terrain and roadmap are
// repaired inside the boxes the moved sessions and the new one cover. The result equals
// the full fold over every session at the same poses, which is kept as the benchmark
// baseline (`full_replay`).

#include <octomap/OcTree.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/change/change_detection.h"
#include "core/pipeline/session_maps.h"
#include "core/planning/navigation_grid.h"
#include "core/planning/planner_options.h"
#include "core/planning/roadmap.h"
#include "core/store/map_store.h"
#include "core/store/session_store.h"
#include "core/terrain/elevation_map.h"
#include "core/terrain/place_clusters.h"
#include "core/terrain/terrain_options.h"

namespace exomap::core::pipeline {

struct MapLayerOptions {
  SessionMapsOptions session_maps;  // octree, carving, bend tolerance, cache bound
  change::ChangeOptions change;
  change::MoveTolerance move_tolerance;  // a session that moved less is not re-folded
  terrain::TerrainOptions terrain;
  planning::PlannerOptions planner;
  // MergeOptions::active_sessions of the merges: sessions older than the newest this many
  // are settled. 0: none is (every moved session is re-folded, however old).
  int active_sessions = 0;
  // Benchmark baseline only: after any merge that moved earlier sessions, cast every moved
  // session's rays again, re-fold the lifelong map over every session and rebuild terrain
  // and roadmap whole (what a merge cost before settled sessions and submaps).
  bool full_replay = false;
  // Session octrees placed at once (0: one per core). The layers do not depend on it.
  int workers = 0;
  // Keep the settled layer in memory between merges. When false (and the builder has a
  // settled loader) it is read back from the committed head version at the start of each
  // merge and dropped again after: the same octree, log-odds and all, for about 0.3 s a
  // merge instead of holding a second map-sized octree while idle.
  bool settled_in_memory = false;
};

// Reads the settled layer of a committed version back (LoadSettledOctree on a MapStore);
// a null tree when the version has none.
using SettledLoader =
    std::function<StatusOr<std::shared_ptr<const octomap::OcTree>>(int64_t version)>;

// Which sessions a settled layer folds, and a digest of their poses when it was folded.
struct SettledSessions {
  std::vector<std::string> ids;  // map-frame sessions in merge order
  uint64_t pose_digest = 0;
  bool operator==(const SettledSessions& other) const = default;
};

// One version's layers. Pointers are null before the first merge (or for a version
// committed before the layers existed).
struct MapLayers {
  int64_t version = 0;
  std::shared_ptr<const octomap::OcTree> lifelong;
  std::shared_ptr<const octomap::OcTree> removed;  // this version's merge only
  std::shared_ptr<const octomap::OcTree> added;
  std::shared_ptr<const terrain::ElevationMap> elevation;
  std::shared_ptr<const planning::Roadmap> roadmap;
  std::vector<terrain::LabelledPlace> places;
  // The lifelong map folded over the settled sessions only (null while none is).
  std::shared_ptr<const octomap::OcTree> settled;
  SettledSessions settled_sessions;
};

// What one merge's layer update did, for logs and benchmarks.
struct LayerUpdateReport {
  bool replayed = false;           // active sessions moved: lifelong map re-folded
  bool settled_rebuilt = false;    // the settled layer was folded again from nothing
  std::vector<std::string> moved;  // the sessions that moved beyond the tolerance
  size_t sessions_folded = 0;      // DetectChanges steps this update ran
  size_t removed_voxels = 0, added_voxels = 0;
  bool roadmap_repaired = false;  // false: built anew
  SessionMapCounters octrees;     // how the session octrees were obtained
  double seconds_octree = 0, seconds_settle = 0, seconds_change = 0, seconds_terrain = 0,
         seconds_roadmap = 0;
  // x-y boxes where cells may have changed (empty: everything).
  std::vector<planning::Region> changed_regions;
};

// Keeps the head version's layers and the session octrees (bounded cache) between merges.
// Not thread-safe: the merge worker owns it.
class MapLayerBuilder {
 public:
  explicit MapLayerBuilder(MapLayerOptions options = {});

  // Where the settled layer is read back from between merges (see
  // MapLayerOptions::settled_in_memory); without one it stays in memory.
  void set_settled_loader(SettledLoader loader) { settled_loader_ = std::move(loader); }

  // Makes `layers` the head's (after loading them from the store).
  void Reset(MapLayers layers);

  // The layers of `next`, the state a merge of `session_id` onto the current head produced.
  // Stores the submaps it builds; otherwise leaves the store and the head as they are
  // (Accept does once the version is committed).
  StatusOr<MapLayers> Compute(SessionStore& store, const MapState& head, const MapState& next,
                              const std::string& session_id, LayerUpdateReport* report);

  // Makes `layers` (from Compute) the head's.
  void Accept(MapLayers layers);

  const MapLayers& head() const { return head_; }
  const MapLayerOptions& options() const { return options_; }
  // Bytes the session octree cache holds now.
  int64_t cached_bytes() const { return session_maps_.cached_bytes(); }

 private:
  // What one update folds, decided once from head, next and the settled layer.
  struct FoldPlan {
    std::vector<std::string> settled_ids;  // map-frame sessions older than the active window
    std::vector<std::string> active_ids;   // the newest ones, the merged session last
    std::vector<std::string> moved;        // sessions whose place in the fold changed
    size_t settle_from = 0;                // settled_ids before it are in head's layer
    bool settled_rebuilt = false;          // head's settled layer does not lead up to next
    bool refold = false;                   // the active sessions are folded again
  };
  FoldPlan PlanFold(const MapState& head, const MapState& next,
                    const std::string& session_id) const;
  // The settled layer for `next`: head's extended by the sessions that left the active
  // window, or folded again from nothing when head's does not lead up to it.
  Status Settle(SessionStore& store, const MapState& next, const FoldPlan& plan, MapLayers& layers,
                LayerUpdateReport& report);
  // Places, on the workers, the octrees this update will fold (into placed_): the sessions
  // to settle, the merged one, and the active ones when the fold is redone (moved are among
  // them).
  Status PlaceAtOnce(SessionStore& store, const MapState& next, const FoldPlan& plan);
  StatusOr<std::shared_ptr<const octomap::OcTree>> OctreeOf(SessionStore& store,
                                                            const MapState& state,
                                                            const std::string& session_id);

  // Whether the settled layer lives in the store between merges rather than in head_.
  bool SettledOutOfMemory() const { return !options_.settled_in_memory && settled_loader_; }
  // Reads head_'s settled layer back when it was dropped and the head has one.
  Status RestoreSettled();

  MapLayerOptions options_;
  SettledLoader settled_loader_;
  SessionMaps session_maps_;
  MapLayers head_;
  SessionMaps::Placed placed_;  // the octrees the running Compute placed at once
};

// The version blobs of `layers` (MapStore names); absent layers give no blob.
std::map<std::string, std::string> LayerBlobs(const MapLayers& layers);

// Loads a committed version's layers from its blobs (absent blobs give null layers) and its
// places from the sessions' labels.
StatusOr<MapLayers> LoadLayers(MapStore& maps, SessionStore& store, const MapState& state,
                               const MapLayerOptions& options);

// The settled layer stored with a version; null when it has none.
StatusOr<std::shared_ptr<const octomap::OcTree>> LoadSettledOctree(MapStore& maps, int64_t version);

}  // namespace exomap::core::pipeline
