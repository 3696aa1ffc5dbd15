#include "core/merge/merge_graph.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <climits>
#include <cmath>
#include <optional>
#include <set>

#include "core/merge/intra_session_loops.h"

namespace exomap::core::merge {
namespace {

using Iso = Eigen::Isometry3d;

// Looks up a vertex's own pose T_m_b in its session header.
const Vertex* FindVertex(const SessionHeader& header, int64_t id) {
  auto it = std::lower_bound(header.vertices.begin(), header.vertices.end(), id,
                             [](const Vertex& v, int64_t x) { return v.id < x; });
  if (it != header.vertices.end() && it->id == id) return &*it;
  for (const Vertex& v : header.vertices) {
    if (v.id == id) return &v;
  }
  return nullptr;
}

// The new session's frame in the frame of previous poses implied by one edge p -> q.
std::optional<Iso> ImpliedAlignment(const InterSessionEdge& e, const std::map<std::string, int>& index,
                                    const std::map<VertexKey, Pose>& start,
                                    const SessionHeader& new_header) {
  const auto p = start.find({index.at(e.from_session), e.from_vertex});
  const Vertex* q = FindVertex(new_header, e.to_vertex);
  if (p == start.end() || q == nullptr) return std::nullopt;
  return AlignmentFromEdge(p->second, e.T_from_to, q->T_m_b).ToIsometry();
}

// Two alignments agree when they place the new session's frame within 0.5 m and 10 degrees.
bool Agree(const Iso& a, const Iso& b) {
  const Iso d = a.inverse() * b;
  return d.translation().norm() < 0.5 && Eigen::AngleAxisd(d.rotation()).angle() < 0.1745;
}

// For each old part (keyed by its anchor), the new edge whose implied alignment most other
// edges into that part agree with (ties: more inliers). A single edge with many inliers can
// still be a wrong match (repeated texture, moved furniture); a consensus rarely is.
std::map<int, const InterSessionEdge*> ConsensusEdgePerPart(
    const std::vector<InterSessionEdge>& new_edges, const std::map<std::string, int>& index,
    const SessionConnectivity& old_parts, const std::map<VertexKey, Pose>& start,
    const SessionHeader& new_header) {
  std::map<int, std::vector<std::pair<const InterSessionEdge*, Iso>>> by_part;
  for (const InterSessionEdge& e : new_edges) {
    if (e.is_intra_session()) continue;
    std::optional<Iso> a = ImpliedAlignment(e, index, start, new_header);
    if (a) by_part[old_parts.part_anchor[index.at(e.from_session)]].push_back({&e, *a});
  }
  std::map<int, const InterSessionEdge*> best;
  for (const auto& [part, edges] : by_part) {
    int best_votes = -1;
    for (const auto& [edge, alignment] : edges) {
      int votes = 0;
      for (const auto& other : edges) votes += Agree(alignment, other.second) ? 1 : 0;
      if (votes > best_votes || (votes == best_votes && edge->inliers > best[part]->inliers)) {
        best_votes = votes;
        best[part] = edge;
      }
    }
  }
  return best;
}

// The map-frame sessions of `previous` outside the newest `active` ones (all when active is
// 0: none), oldest first, as indices of `sessions`; InvalidArgument when `sessions` does not
// begin with previous.sessions.
StatusOr<std::vector<int>> SessionsOutsideWindow(const std::vector<std::string>& sessions,
                                                 const MapState& previous, int active) {
  std::vector<int> map_frame;
  for (size_t i = 0; i < previous.sessions.size(); ++i) {
    if (!previous.disconnected.count(previous.sessions[i])) {
      map_frame.push_back(static_cast<int>(i));
    }
  }
  std::vector<int> outside;
  for (size_t k = 0; active > 0 && k + active < map_frame.size(); ++k) {
    if (sessions[map_frame[k]] != previous.sessions[map_frame[k]]) {
      return InvalidArgument("the merge's sessions are not the previous map's in merge order");
    }
    outside.push_back(map_frame[k]);
  }
  return outside;
}

// Of `outside`, the at most `most` sessions the most new inter-session edges reach (ties: the
// newer), which move in this merge though older than the window.
std::set<int> ReachedSessions(const std::vector<int>& outside,
                              const std::vector<InterSessionEdge>& new_edges,
                              const std::map<std::string, int>& index, int most) {
  std::map<int, int> edges_into;
  for (const InterSessionEdge& e : new_edges) {
    if (e.is_intra_session()) continue;
    const int from = index.at(e.from_session);
    if (std::find(outside.begin(), outside.end(), from) != outside.end()) ++edges_into[from];
  }
  std::vector<std::pair<int, int>> ranked;  // (edges, session)
  for (const auto& [session, count] : edges_into) ranked.push_back({count, session});
  std::sort(ranked.rbegin(), ranked.rend());
  std::set<int> reached;
  for (size_t i = 0; i < ranked.size() && static_cast<int>(i) < most; ++i) {
    reached.insert(ranked[i].second);
  }
  return reached;
}

// Holds constant every map-frame session of `previous` but the newest
// options.active_sessions ones (0 holds none) and up to options.reached_sessions older ones
// that `new_edges` reach. Sessions are indexed as in `sessions`.
Status HoldOldSessions(const std::vector<std::string>& sessions, const MapState& previous,
                       const std::vector<InterSessionEdge>& new_edges,
                       const std::map<std::string, int>& index, const MergeOptions& options,
                       PoseGraph* graph) {
  auto outside = SessionsOutsideWindow(sessions, previous, options.active_sessions);
  if (!outside.ok()) return outside.status();
  const std::set<int> reached =
      ReachedSessions(*outside, new_edges, index, options.reached_sessions);
  for (int session : *outside) {
    if (!reached.count(session)) EXOMAP_RETURN_IF_ERROR(graph->SetSessionConstant(session));
  }
  return Status::Ok();
}

}  // namespace

StatusOr<GraphOutcome> OptimiseMergedGraph(const std::vector<std::string>& sessions,
                                           const std::map<std::string, SessionHeader>& headers,
                                           const MapState& previous,
                                           const std::vector<InterSessionEdge>& new_edges,
                                           const MergeOptions& options) {
  const int n = static_cast<int>(sessions.size());
  const int new_index = n - 1;
  std::map<std::string, int> index;
  for (int i = 0; i < n; ++i) index[sessions[i]] = i;
  const SessionHeader& new_header = headers.at(sessions[new_index]);

  PoseGraph graph;
  for (int i = 0; i < n; ++i) {
    const SessionHeader& h = headers.at(sessions[i]);
    EXOMAP_RETURN_IF_ERROR(graph.AddSession(i, h.vertices));
    EXOMAP_RETURN_IF_ERROR(graph.AddSessionEdges(i, h.edges));
  }
  // Inter-session edges: the previous ones, then the new ones.
  std::vector<std::pair<VertexKey, VertexKey>> links;
  std::vector<std::pair<int, int>> old_links;
  auto add = [&](const InterSessionEdge& e, bool is_new) -> Status {
    auto from = index.find(e.from_session);
    auto to = index.find(e.to_session);
    if (from == index.end() || to == index.end() ||
        (is_new && (to->second != new_index ||
                    (from->second == new_index) != e.is_intra_session()))) {
      return InvalidArgument("inter-session edge " + e.from_session + "/" +
                             std::to_string(e.from_vertex) + " -> " + e.to_session + "/" +
                             std::to_string(e.to_vertex) +
                             " names a session not in this merge (new edges must go from a merged "
                             "session, or from the new session itself, to the new one)");
    }
    const VertexKey a{from->second, e.from_vertex}, b{to->second, e.to_vertex};
    if (e.is_intra_session()) {
      return graph.AddEdge(a, b, e.T_from_to, e.information, EdgeKind::kLoop);
    }
    EXOMAP_RETURN_IF_ERROR(
        graph.AddEdge(a, b, e.T_from_to, e.information, EdgeKind::kInterSession));
    links.push_back({a, b});
    if (!is_new) old_links.push_back({a.session, b.session});
    return Status::Ok();
  };
  for (const InterSessionEdge& e : previous.inter_session_edges)
    EXOMAP_RETURN_IF_ERROR(add(e, false));
  for (const InterSessionEdge& e : new_edges) EXOMAP_RETURN_IF_ERROR(add(e, true));

  // Warm start: previous poses (each old part in its own frame), bridged parts re-framed.
  auto old_parts = FindConnectedSessions(std::max(new_index, 1), old_links, 0);
  if (!old_parts.ok()) return old_parts.status();
  std::map<VertexKey, Pose> start;
  for (const auto& [key, pose] : previous.poses) {
    auto it = index.find(key.first);
    if (it != index.end() && it->second != new_index) start[{it->second, key.second}] = pose;
  }
  Pose T_target_new;  // the new session's own frame in the frame it joins
  const auto best = ConsensusEdgePerPart(new_edges, index, *old_parts, start, new_header);
  if (!best.empty()) {
    const InterSessionEdge& e = *best.begin()->second;  // the smallest anchor: the target
    const auto p = start.find({index.at(e.from_session), e.from_vertex});
    const Vertex* q = FindVertex(new_header, e.to_vertex);
    if (p == start.end() || q == nullptr) {
      return InvalidArgument("inter-session edge names a vertex without a pose");
    }
    T_target_new = AlignmentFromEdge(p->second, e.T_from_to, q->T_m_b);
    for (auto it = std::next(best.begin()); it != best.end(); ++it) {
      const InterSessionEdge& b = *it->second;
      const auto bp = start.find({index.at(b.from_session), b.from_vertex});
      const Vertex* bq = FindVertex(new_header, b.to_vertex);
      if (bp == start.end() || bq == nullptr) continue;
      // T_target_part = T_target_q · T_p_q⁻¹ · T_part_p⁻¹.
      const Iso T_target_q = T_target_new.ToIsometry() * bq->T_m_b.ToIsometry();
      const Iso T_target_part =
          T_target_q * b.T_from_to.ToIsometry().inverse() * bp->second.ToIsometry().inverse();
      for (auto& [key, pose] : start) {
        if (key.session < new_index && old_parts->part_anchor[key.session] == it->first) {
          pose = Pose::FromIsometry(T_target_part * pose.ToIsometry());
        }
      }
    }
  }
  graph.SetPoses(WarmStartPoses(start, new_index, new_header.vertices, T_target_new));

  auto connectivity = FindConnectedSessions(n, SessionLinks(links), 0);
  if (!connectivity.ok()) return connectivity.status();
  EXOMAP_RETURN_IF_ERROR(AnchorParts(*connectivity, options.gauge, &graph));
  EXOMAP_RETURN_IF_ERROR(HoldOldSessions(sessions, previous, new_edges, index, options, &graph));

  GraphOutcome outcome;
  outcome.disconnected = connectivity->disconnected;
  auto result = graph.Optimize(options.pose_graph);
  if (!result.ok()) {
    outcome.reason = "pose-graph optimisation failed: " + result.status().message();
    return outcome;
  }
  outcome.result = *result;
  std::vector<int> earlier(new_index), reanchored;
  for (int i = 0; i < new_index; ++i) {
    earlier[i] = i;
    if (previous.disconnected.count(sessions[i])) reanchored.push_back(i);
  }
  const Status plausible =
      CheckDisplacement(*result, earlier, options.displacement, reanchored);
  if (!plausible.ok()) {
    outcome.reason = "implausible merge: " + plausible.message();
    for (const SessionDisplacement& d : result->displacement) {  // name the sessions by id
      const bool was_apart = previous.disconnected.count(sessions[d.session]) > 0;
      if (d.session < new_index && !MovedPlausibly(d, options.displacement, was_apart)) {
        outcome.reason += "; session " + std::to_string(d.session) + " is " + sessions[d.session];
      }
    }
    return outcome;
  }
  for (const auto& [key, pose] : graph.Poses())
    outcome.poses[{sessions[key.session], key.id}] = pose;
  outcome.accepted = true;
  return outcome;
}

int EdgeConsistencyOptions::SupportNeeded(int registrable_keyframes) const {
  const int floor = std::min(short_session_support, min_support);
  return std::max(floor, std::min(min_support, registrable_keyframes));
}

const DriftGate& EdgeConsistencyOptions::GateFor(int registrable_keyframes) const {
  return SupportNeeded(registrable_keyframes) < min_support ? short_session_gate : gate;
}

StatusOr<std::vector<InterSessionEdge>> KeepConsistentEdges(
    const std::vector<InterSessionEdge>& edges, const MapState& previous,
    const SessionHeader& new_header, int registrable_keyframes,
    const EdgeConsistencyOptions& options, int* dropped) {
  *dropped = 0;
  if (!options.enabled || previous.sessions.empty()) return edges;
  std::map<std::string, int> index;
  for (size_t i = 0; i < previous.sessions.size(); ++i) index[previous.sessions[i]] = i;
  std::vector<std::pair<int, int>> links;
  for (const InterSessionEdge& e : previous.inter_session_edges) {
    if (!e.is_intra_session() && index.count(e.from_session) && index.count(e.to_session)) {
      links.push_back({index[e.from_session], index[e.to_session]});
    }
  }
  auto parts = FindConnectedSessions(static_cast<int>(previous.sessions.size()), links, 0);
  if (!parts.ok()) return parts.status();
  std::map<int64_t, Iso> own;
  for (const Vertex& v : new_header.vertices) own[v.id] = v.T_m_b.ToIsometry();
  const std::map<int64_t, double> path = PathLengths(new_header);
  // Per edge: its part (-1 when it cannot be checked) and the map pose of its old vertex.
  const size_t n = edges.size();
  std::vector<int> part(n, -1);
  std::vector<Iso> T_map_p(n, Iso::Identity());
  for (size_t i = 0; i < n; ++i) {
    const auto s = index.find(edges[i].from_session);
    const auto p = previous.poses.find({edges[i].from_session, edges[i].from_vertex});
    if (s == index.end() || p == previous.poses.end() || !own.count(edges[i].to_vertex)) continue;
    part[i] = parts->part_anchor[s->second];
    T_map_p[i] = p->second.ToIsometry();
  }
  const int support = options.SupportNeeded(registrable_keyframes);
  const DriftGate& gate = options.GateFor(registrable_keyframes);
  auto agree = [&](size_t i, size_t j) {
    if (i == j) return true;
    const InterSessionEdge &a = edges[i], &b = edges[j];
    const Iso via_map = a.T_from_to.ToIsometry().inverse() * T_map_p[i].inverse() * T_map_p[j] *
                        b.T_from_to.ToIsometry();
    const Iso odometry = own.at(a.to_vertex).inverse() * own.at(b.to_vertex);
    return gate.Admits(odometry.inverse() * via_map,
                               std::abs(path.at(b.to_vertex) - path.at(a.to_vertex)));
  };
  std::map<int, size_t> winner;  // per part
  std::map<int, int> best_votes;
  for (size_t i = 0; i < n; ++i) {
    if (part[i] < 0) continue;
    int votes = 0;
    for (size_t j = 0; j < n; ++j) votes += part[j] == part[i] && agree(i, j);
    auto it = best_votes.find(part[i]);
    if (it == best_votes.end() || votes > it->second ||
        (votes == it->second && edges[i].inliers > edges[winner[part[i]]].inliers)) {
      best_votes[part[i]] = votes;
      winner[part[i]] = i;
    }
  }
  std::vector<InterSessionEdge> kept;
  for (size_t i = 0; i < n; ++i) {
    const bool supported = part[i] >= 0 && best_votes.at(part[i]) >= support;
    if (part[i] < 0 || (supported && agree(winner.at(part[i]), i))) {
      kept.push_back(edges[i]);
    } else {
      ++*dropped;
    }
  }
  return kept;
}

MapFrameShift MeasureMapFrameShift(const MapState& before, const MapState& after) {
  MapFrameShift shift;
  if (before.sessions.empty()) return shift;
  const std::string& first = before.sessions.front();
  const auto anchor = before.poses.lower_bound({first, INT64_MIN});
  if (anchor == before.poses.end() || anchor->first.first != first) return shift;
  const auto moved = after.poses.find(anchor->first);
  if (moved == after.poses.end()) return shift;
  shift.anchor_m = (moved->second.translation - anchor->second.translation).norm();
  shift.anchor_rad = moved->second.rotation.angularDistance(anchor->second.rotation);

  std::vector<Eigen::Vector3d> from, to;
  for (auto it = anchor; it != before.poses.end() && it->first.first == first; ++it) {
    const auto& [key, pose] = *it;
    const auto now = after.poses.find(key);
    if (now == after.poses.end()) continue;
    from.push_back(pose.translation);
    to.push_back(now->second.translation);
  }
  if (from.size() < 3) return shift;
  Eigen::Matrix3Xd a(3, from.size()), b(3, to.size());
  for (size_t i = 0; i < from.size(); ++i) {
    a.col(i) = from[i];
    b.col(i) = to[i];
  }
  const Eigen::Matrix4d fit = Eigen::umeyama(a, b, /*with_scaling=*/false);
  if (!fit.allFinite()) return shift;
  Iso rigid = Iso::Identity();
  rigid.matrix() = fit;
  const Eigen::Vector3d p = anchor->second.translation;
  shift.rigid_m = (rigid * p - p).norm();
  shift.rigid_rad = Eigen::AngleAxisd(rigid.rotation()).angle();
  return shift;
}

StatusOr<GraphOutcome> OptimiseFirstSession(const SessionHeader& header,
                                            const std::vector<InterSessionEdge>& loops,
                                            const MergeOptions& options) {
  GraphOutcome outcome;
  if (loops.empty()) {
    for (const Vertex& v : header.vertices) outcome.poses[{header.id, v.id}] = v.T_m_b;
    outcome.accepted = true;
    return outcome;
  }
  PoseGraph graph;
  EXOMAP_RETURN_IF_ERROR(graph.AddSession(0, header.vertices));
  EXOMAP_RETURN_IF_ERROR(graph.AddSessionEdges(0, header.edges));
  for (const InterSessionEdge& e : loops) {
    if (!e.is_intra_session() || e.from_session != header.id) {
      return InvalidArgument("a loop edge of the first session joins session " + e.from_session +
                             " to " + e.to_session);
    }
    EXOMAP_RETURN_IF_ERROR(graph.AddEdge({0, e.from_vertex}, {0, e.to_vertex}, e.T_from_to,
                                         e.information, EdgeKind::kLoop));
  }
  EXOMAP_RETURN_IF_ERROR(graph.SetConstant({0, header.vertices.front().id}));
  auto result = graph.Optimize(options.pose_graph);
  if (!result.ok()) {
    outcome.reason = "pose-graph optimisation failed: " + result.status().message();
    return outcome;
  }
  outcome.result = *result;
  for (const auto& [key, pose] : graph.Poses()) outcome.poses[{header.id, key.id}] = pose;
  outcome.accepted = true;
  return outcome;
}

}  // namespace exomap::core::merge
