#pragma once
// The events the daemon publishes and the client library receives, one definition for both
// sides: a session's merge progress (WatchSession) and a change of the head map (WatchMap).
// Plain structs of core types; api/session_convert.h and api/navigation_convert.h carry
// them across the wire.

#include <cstdint>
#include <string>
#include <vector>

#include "core/merge/merge_stage.h"
#include "core/planning/navigation_grid.h"
#include "core/session/session.h"

namespace exomap::api {

// Where one session's merge stands (exomap.v1.MergeProgress).
struct MergeProgress {
  std::string session_id;
  core::merge::MergeStage stage = core::merge::MergeStage::kQueued;
  double fraction = 0;  // within the stage, 0..1
  core::SessionState state = core::SessionState::kReceived;
  std::string reason;  // why rejected or disconnected; empty otherwise
  int64_t keyframes_done = 0;
  int64_t candidates = 0;
  int64_t inter_session_edges = 0;
  int64_t map_version = 0;  // the version this merge committed; 0 until committed
  bool done = false;        // the last event of the merge
};

// A new head map version (exomap.v1.MapEvent).
struct MapEvent {
  int64_t sequence = 0;  // 1, 2, 3... per daemon run
  int64_t version = 0;   // the new head version
  core::merge::MapEventKind kind = core::merge::MapEventKind::kCurrent;
  std::string session_id;  // the merged session; empty otherwise
  // x-y boxes (min, max) of the map frame whose cells changed; empty when unknown (all).
  std::vector<core::planning::Region> changed_regions;
};

}  // namespace exomap::api
