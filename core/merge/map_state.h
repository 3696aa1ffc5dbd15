#pragma once
// The lifelong map's pose state after a merge: which sessions are in it, every merged
// vertex's optimised pose in the map frame, and the inter-session edges that link them.
// The map frame is the first merged session's own frame (docs/architecture.md, "Data model").

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/session/session.h"

namespace exomap::core {

// A merged vertex: (session id, vertex id).
using MapVertexKey = std::pair<std::string, int64_t>;

// A relative pose between keyframes of two sessions, found by place recognition and PnP.
// When both ends are in the same session it is a loop closure found by the merge
// (intra-session; optimised as a loop edge and never counted as a link between sessions).
struct InterSessionEdge {
  std::string from_session;  // the earlier session's keyframe (the candidate, bp)
  int64_t from_vertex = 0;
  std::string to_session;  // the new session's keyframe (the query, bq)
  int64_t to_vertex = 0;
  Pose T_from_to;                               // T̂(bp, bq)
  Matrix6d information = Matrix6d::Identity();  // ordered (x, y, z, rx, ry, rz)
  int inliers = 0;
  bool operator==(const InterSessionEdge& other) const = default;
  bool is_intra_session() const { return from_session == to_session; }
};

struct MapState {
  int64_t version = 0;  // 0: the empty map before any merge
  std::vector<std::string>
      sessions;  // merged sessions in merge order; sessions[0] is the map frame
  std::map<MapVertexKey, Pose> poses;  // T_map_base of every vertex of every merged session
  std::vector<InterSessionEdge> inter_session_edges;  // and the merge's intra-session loops
  std::set<std::string> disconnected;  // merged sessions with no chain of edges to sessions[0]
  bool operator==(const MapState& other) const = default;
};

}  // namespace exomap::core
