#pragma once
// The map version queries are answered from: an immutable snapshot (poses, lifelong octree,
// elevation map, roadmap, places) swapped atomically when a merge commits or an
// administrator rolls back, so a query never sees half a version. Watchers (WatchMap) wait
// here for the next event.

#include <Eigen/Core>
#include <condition_variable>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "api/events.h"
#include "core/localization/localizer.h"
#include "core/merge/map_state.h"
#include "core/terrain/elevation_map.h"
#include "core/terrain/place_clusters.h"

namespace octomap {
class OcTree;
}
namespace exomap::core::planning {
class Roadmap;
}

namespace exomap::server {

using core::terrain::LabelledPlace;

// One committed map version, as queries see it. Every pointer may be null when the stage
// has nothing yet (e.g. before the first merge).
struct MapSnapshot {
  int64_t version = 0;
  core::MapState state;
  std::shared_ptr<const octomap::OcTree> lifelong;
  std::shared_ptr<const core::terrain::ElevationMap> elevation;
  std::shared_ptr<const core::planning::Roadmap> roadmap;
  std::vector<LabelledPlace> places;
  // What Localize searches at this version; null before the first merge.
  std::shared_ptr<const core::localization::LocalizationIndex> localization;
};

// What changed between two snapshots, for WatchMap.
using api::MapEvent;

class MapView {
 public:
  // The snapshot queries use now; never null (an empty version 0 before any merge).
  std::shared_ptr<const MapSnapshot> Current() const;

  // Makes `snapshot` current and wakes watchers with `event` (its sequence is assigned here).
  void Publish(std::shared_ptr<const MapSnapshot> snapshot, MapEvent event);

  // Waits until an event with sequence > after_sequence exists or `deadline` passes;
  // returns the oldest such event still kept (the last 64 are), or nullopt on timeout.
  std::optional<MapEvent> WaitForEvent(int64_t after_sequence,
                                       std::chrono::steady_clock::time_point deadline) const;

  // The sequence of the newest event; 0 before any.
  int64_t LastSequence() const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::shared_ptr<const MapSnapshot> current_ = std::make_shared<MapSnapshot>();
  std::vector<MapEvent> events_;  // the newest 64
  int64_t last_sequence_ = 0;
};

}  // namespace exomap::server
