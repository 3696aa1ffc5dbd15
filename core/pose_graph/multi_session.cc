#include "core/pose_graph/multi_session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/common/union_find.h"

namespace exomap::core {
StatusOr<SessionConnectivity> FindConnectedSessions(
    int num_sessions, const std::vector<std::pair<int, int>>& inter_session_links, int anchor) {
  if (num_sessions < 1) return InvalidArgument("connectivity needs at least one session");
  if (anchor < 0 || anchor >= num_sessions) {
    return InvalidArgument("anchor session " + std::to_string(anchor) + " is out of range");
  }
  UnionFind parts(static_cast<size_t>(num_sessions));  // each part named by its smallest session
  for (const auto& [a, b] : inter_session_links) {
    if (a < 0 || a >= num_sessions || b < 0 || b >= num_sessions) {
      return InvalidArgument("inter-session link " + std::to_string(a) + "-" + std::to_string(b) +
                             " names a session outside 0.." + std::to_string(num_sessions - 1));
    }
    parts.Unite(a, b);
  }
  SessionConnectivity result;
  result.anchor = anchor;
  const int anchor_root = parts.Find(anchor);
  for (int s = 0; s < num_sessions; ++s) {
    const int root = parts.Find(s);
    result.part_anchor.push_back(root == anchor_root ? anchor : root);
    result.connected.push_back(root == anchor_root);
    if (root != anchor_root) result.disconnected.push_back(s);
  }
  return result;
}

std::vector<std::pair<int, int>> SessionLinks(
    const std::vector<std::pair<VertexKey, VertexKey>>& inter_session_edges) {
  std::vector<std::pair<int, int>> links;
  for (const auto& [from, to] : inter_session_edges) {
    if (from.session != to.session) links.emplace_back(from.session, to.session);
  }
  return links;
}

Status AnchorParts(const SessionConnectivity& connectivity, PartGauge gauge, PoseGraph* graph) {
  std::vector<int> anchors = connectivity.part_anchor;
  std::sort(anchors.begin(), anchors.end());
  anchors.erase(std::unique(anchors.begin(), anchors.end()), anchors.end());
  for (int session : anchors) {
    if (gauge == PartGauge::kWholeSession) {
      EXOMAP_RETURN_IF_ERROR(graph->SetSessionConstant(session));
      continue;
    }
    const std::vector<Vertex> vertices = graph->SessionVertices(session);
    if (vertices.empty()) {
      return NotFound("session " + std::to_string(session) + " has no vertices to anchor");
    }
    EXOMAP_RETURN_IF_ERROR(graph->SetConstant({session, vertices.front().id}));
  }
  return Status::Ok();
}

Pose AlignmentFromEdge(const Pose& T_map_p, const Pose& T_p_q, const Pose& T_s_q) {
  return Pose::FromIsometry(T_map_p.ToIsometry() * T_p_q.ToIsometry() *
                            T_s_q.ToIsometry().inverse());
}

std::map<VertexKey, Pose> WarmStartPoses(const std::map<VertexKey, Pose>& previous, int new_session,
                                         const std::vector<Vertex>& new_vertices,
                                         const Pose& T_map_new) {
  std::map<VertexKey, Pose> poses = previous;
  const Eigen::Isometry3d T = T_map_new.ToIsometry();
  for (const Vertex& vertex : new_vertices) {
    poses.emplace(VertexKey{new_session, vertex.id},
                  Pose::FromIsometry(T * vertex.T_m_b.ToIsometry()));
  }
  return poses;
}

namespace {

double TranslationLimit(const SessionDisplacement& d, const DisplacementLimits& limits) {
  return limits.max_translation + limits.translation_per_metre * d.path_length;
}

double RotationLimit(const SessionDisplacement& d, const DisplacementLimits& limits) {
  return limits.max_rotation + limits.rotation_per_metre * d.path_length;
}

}  // namespace

bool MovedPlausibly(const SessionDisplacement& d, const DisplacementLimits& limits,
                    bool reanchored) {
  const double moved = reanchored ? d.max_deformation : d.max_translation;
  const double turned = reanchored ? d.max_deformation_rotation : d.max_rotation;
  return moved <= TranslationLimit(d, limits) && turned <= RotationLimit(d, limits);
}

Status CheckDisplacement(const PoseGraphResult& result, const std::vector<int>& sessions,
                         const DisplacementLimits& limits, const std::vector<int>& reanchored) {
  auto listed = [](const std::vector<int>& list, int s) {
    return std::find(list.begin(), list.end(), s) != list.end();
  };
  for (const SessionDisplacement& d : result.displacement) {
    if (!listed(sessions, d.session)) continue;
    const bool rigid_free = listed(reanchored, d.session);
    if (MovedPlausibly(d, limits, rigid_free)) continue;
    char text[320];
    std::snprintf(text, sizeof(text),
                  "the merge moved earlier session %d implausibly: %s up to %.3f m (vertex %lld) "
                  "and %.1f deg, limits %.3f m and %.1f deg for its %.1f m walk",
                  d.session, rigid_free ? "bent it" : "moved it",
                  rigid_free ? d.max_deformation : d.max_translation,
                  static_cast<long long>(rigid_free ? d.worst_deformed_vertex : d.worst_vertex),
                  (rigid_free ? d.max_deformation_rotation : d.max_rotation) * 180.0 / M_PI,
                  TranslationLimit(d, limits), RotationLimit(d, limits) * 180.0 / M_PI,
                  d.path_length);
    return FailedPrecondition(text);
  }
  return Status::Ok();
}

}  // namespace exomap::core
