#pragma once
// Helpers the merge pipeline uses around PoseGraph: which sessions are linked to the map,
// anchoring each linked part, initial alignment and warm start, and the check that rejects
// a merge which moved earlier sessions implausibly.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/common/status.h"
#include "core/pose_graph/pose_graph.h"
#include "core/session/session.h"

namespace exomap::core {

// Which sessions are linked to the anchor (map) session by chains of inter-session edges.
struct SessionConnectivity {
  int anchor = 0;
  // Per session index: the smallest session index of its linked part (its own anchor).
  std::vector<int> part_anchor;
  // Per session index: true when linked to `anchor`; the rest are to be marked disconnected.
  std::vector<bool> connected;
  // Session indices not linked to `anchor`, ascending.
  std::vector<int> disconnected;
};

// Groups sessions 0..num_sessions-1 by the (session, session) pairs of accepted
// inter-session edges (union-find). kInvalidArgument for an index out of range.
StatusOr<SessionConnectivity> FindConnectedSessions(
    int num_sessions, const std::vector<std::pair<int, int>>& inter_session_links, int anchor = 0);

// The session pairs of every kInterSession edge between different sessions of the graph
// input, given each edge's endpoint sessions.
std::vector<std::pair<int, int>> SessionLinks(
    const std::vector<std::pair<VertexKey, VertexKey>>& inter_session_edges);

// What holds a linked part of the graph still (its gauge): its anchor session, the part's
// smallest session index (session 0 for the map frame).
enum class PartGauge {
  kWholeSession,  // every vertex of the anchor session: no later session corrects its drift
  kFirstVertex,   // the anchor session's smallest vertex id: its other vertices move with
                  // the loop closures of later sessions (maplab fixes a mission the same way)
};

// Holds each linked part's gauge constant (PartGauge), so every part has a fixed frame and
// the problem is never singular. The map anchor is part of this. kNotFound for an empty
// session.
Status AnchorParts(const SessionConnectivity& connectivity, PartGauge gauge, PoseGraph* graph);

// The initial alignment of session s implied by one inter-session edge p -> q with p already
// in the map frame and q in s: T_map_s = T_map_p · T_p_q · T_s_q⁻¹.
Pose AlignmentFromEdge(const Pose& T_map_p, const Pose& T_p_q, const Pose& T_s_q);

// Initial values for a re-optimisation: the previous solution as is, plus the new session's
// vertices mapped into the map frame by T_map_new (previous entries win on a clash).
std::map<VertexKey, Pose> WarmStartPoses(const std::map<VertexKey, Pose>& previous, int new_session,
                                         const std::vector<Vertex>& new_vertices,
                                         const Pose& T_map_new);

// Largest plausible movement of an already merged session's vertices in one merge.
struct DisplacementLimits {
  double max_translation = 0.5;  // metres, for any session
  double max_rotation = 0.1;     // radians (~5.7 degrees)
  // Correcting odometry drift moves a walk more the longer it is: per metre of a session's
  // path the limits grow by these (2 % of the distance walked, ~0.3 degrees per metre).
  double translation_per_metre = 0.02;
  double rotation_per_metre = 0.005;
};

// True when the session's move is plausible: its largest vertex move (or, for a session
// `reanchored` from a part not linked to the map before, what is left of it after the best
// rigid motion) within the limits grown by its path length. A rigid re-anchoring of a whole
// part is plausible at any size; a session bent or torn by wrong edges is not.
bool MovedPlausibly(const SessionDisplacement& d, const DisplacementLimits& limits,
                    bool reanchored);

// Ok when every listed session moved plausibly (MovedPlausibly, `reanchored` naming the
// sessions of parts not linked to the map before); otherwise kFailedPrecondition naming the
// session, its worst vertex, how far it moved and the limits that applied.
Status CheckDisplacement(const PoseGraphResult& result, const std::vector<int>& sessions,
                         const DisplacementLimits& limits = {},
                         const std::vector<int>& reanchored = {});

}  // namespace exomap::core
