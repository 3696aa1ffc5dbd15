#pragma once
// Stage 3 of a merge: initial alignment of the new session (and of formerly separate parts
// it bridges), the pose graph of every merged session with all inter-session edges, the
// optimisation and the plausibility check.

#include <map>
#include <string>
#include <vector>

#include "core/merge/map_merger.h"

namespace exomap::core::merge {

// The optimised graph of a merge.
struct GraphOutcome {
  bool accepted = false;
  std::string reason;  // why the optimisation or the displacement check refused it
  PoseGraphResult result;
  std::map<MapVertexKey, Pose> poses;  // every vertex, in its part's frame
  std::vector<int> disconnected;       // session indices with no chain to session 0
};

// Builds and optimises the graph of `sessions` (previous.sessions then the new one, whose
// headers are in `headers`), with previous.inter_session_edges plus `new_edges` (all to the
// new session; those with both ends in the new session are its loop edges). Earlier
// sessions start at previous.poses; a bridged part is moved into the frame of the part it
// joins; the new session is aligned by the consensus of its inter-session edges.
StatusOr<GraphOutcome> OptimiseMergedGraph(const std::vector<std::string>& sessions,
                                           const std::map<std::string, SessionHeader>& headers,
                                           const MapState& previous,
                                           const std::vector<InterSessionEdge>& new_edges,
                                           const MergeOptions& options);

// The registered edges of a merge (all from merged sessions to `new_header`'s session) that
// agree, per part of the map, with the edge most others agree with (EdgeConsistencyOptions,
// within GateFor(registrable_keyframes)), in input order, and none into a part fewer than
// SupportNeeded(registrable_keyframes) of them agree on; *dropped counts the others. Edges
// whose map vertex has no pose are kept. `registrable_keyframes`: the new session's
// keyframes with a BoW vector (each gives at most one edge).
StatusOr<std::vector<InterSessionEdge>> KeepConsistentEdges(
    const std::vector<InterSessionEdge>& edges, const MapState& previous,
    const SessionHeader& new_header, int registrable_keyframes,
    const EdgeConsistencyOptions& options, int* dropped);

// How far the map frame moved from one version to the next, as a controller holding poses
// in it would see. The map frame is the first session's own frame, so it is measured on that
// session: its anchor (smallest vertex id) and the best rigid motion (least squares, no
// scale) of all its vertices from their old to their new positions, evaluated at the anchor.
// Held whole, the first session gives 0 for both; held by its first vertex, the anchor stays
// at 0 and the rigid part says how much correcting the first walk turned the map about it.
struct MapFrameShift {
  double anchor_m = 0, anchor_rad = 0;  // the anchor vertex's own move
  double rigid_m = 0, rigid_rad = 0;    // the first session's rigid motion, at the anchor
};

// MapFrameShift of `after` against `before`; all zero when `before` is empty. The rigid part
// needs 3 vertices and is 0 with fewer.
MapFrameShift MeasureMapFrameShift(const MapState& before, const MapState& after);

// Optimises the first session alone (its own edges plus `loops`, all within it) with its
// first vertex held at its uploaded pose, so the map frame stays the session's own frame.
// Without loops the poses are the uploaded ones and nothing is optimised.
StatusOr<GraphOutcome> OptimiseFirstSession(const SessionHeader& header,
                                            const std::vector<InterSessionEdge>& loops,
                                            const MergeOptions& options);

}  // namespace exomap::core::merge
