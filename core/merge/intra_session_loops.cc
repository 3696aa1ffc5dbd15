#include "core/merge/intra_session_loops.h"

#include <cmath>
#include <map>
#include <mutex>
#include <optional>

#include "core/common/parallel.h"
#include "core/common/stopwatch.h"
#include "core/merge/merge_candidates.h"

namespace exomap::core::merge {
namespace {

Status CheckLoopOptions(const IntraSessionLoopOptions& o) {
  if (o.top_k < 1) return InvalidArgument("loops.top_k must be at least 1");
  if (o.min_time_gap_s < 0 || o.min_vertex_gap < 0) {
    return InvalidArgument("loops.min_time_gap_s and loops.min_vertex_gap must not be negative");
  }
  return Status::Ok();
}

// True when the loop agrees with the uploaded poses within the drift the options allow.
bool AgreesWithOdometry(const InterSessionEdge& loop, const std::map<int64_t, Pose>& poses,
                        const std::map<int64_t, double>& path, const IntraSessionLoopOptions& o) {
  const auto a = poses.find(loop.from_vertex), b = poses.find(loop.to_vertex);
  if (a == poses.end() || b == poses.end()) return false;
  const Eigen::Isometry3d odometry = a->second.ToIsometry().inverse() * b->second.ToIsometry();
  const Eigen::Isometry3d d = odometry.inverse() * loop.T_from_to.ToIsometry();
  return o.odometry_gate.Admits(d, std::abs(path.at(loop.to_vertex) - path.at(loop.from_vertex)));
}

}  // namespace

std::map<int64_t, double> PathLengths(const SessionHeader& session) {
  std::map<int64_t, double> out;
  double s = 0;
  for (size_t i = 0; i < session.vertices.size(); ++i) {
    if (i > 0) {
      s += (session.vertices[i].T_m_b.translation - session.vertices[i - 1].T_m_b.translation)
               .norm();
    }
    out[session.vertices[i].id] = s;
  }
  return out;
}

bool DriftGate::Admits(const Eigen::Isometry3d& d, double s) const {
  return d.translation().norm() <= translation + translation_per_metre * s &&
         Eigen::AngleAxisd(d.rotation()).angle() <= rotation + rotation_per_metre * s;
}

StatusOr<std::vector<InterSessionEdge>> FindIntraSessionLoops(
    SessionStore& store, const SessionHeader& session, const std::vector<PendingKeyframe>& pending,
    uint32_t num_words, const MergeOptions& options, MergeDiagnostics* diagnostics,
    const ProgressCallback& progress) {
  std::vector<InterSessionEdge> loops;
  const IntraSessionLoopOptions& o = options.loops;
  if (!o.enabled) return loops;
  EXOMAP_RETURN_IF_ERROR(CheckLoopOptions(o));
  // Keyframes are indexed as they are visited, so each pair is proposed once (later -> earlier).
  recognition::KeyframeDatabase own(num_words);
  const std::map<int64_t, double> path = PathLengths(session);
  std::map<int64_t, Pose> poses;
  for (const Vertex& v : session.vertices) poses[v.id] = v.T_m_b;
  // Proposals first, in keyframe order (the index grows as keyframes are visited)...
  std::vector<std::vector<CandidateRef>> proposals(pending.size());
  for (size_t i = 0; i < pending.size(); ++i) {
    const PendingKeyframe& kf = pending[i];
    Stopwatch watch;
    auto results = own.Query(kf.bow, o.top_k,
                             recognition::QueryFilter::IntraSession(0, kf.timestamp, kf.vertex_id,
                                                                    o.min_time_gap_s,
                                                                    o.min_vertex_gap));
    if (!results.ok()) return results.status();
    EXOMAP_RETURN_IF_ERROR(own.Add(0, kf.vertex_id, kf.timestamp, kf.bow));
    diagnostics->seconds.loop_recognition += watch.Seconds();
    for (const recognition::QueryResult& r : *results) {
      if (r.score >= o.min_bow_score) proposals[i].push_back({&session, r.vertex_id});
    }
    diagnostics->loop_candidates_queried += static_cast<int>(proposals[i].size());
  }
  // ...then their registrations, on the merge's workers, each into its own slot.
  std::vector<std::optional<InterSessionEdge>> registered(pending.size());
  std::vector<RegistrationTally> tallies(pending.size());
  std::mutex progress_mutex;
  size_t done = 0;
  const Stopwatch watch;
  EXOMAP_RETURN_IF_ERROR(ParallelFor(pending.size(), options.workers, [&](size_t i) {
    Status status = Status::Ok();
    if (!proposals[i].empty()) {
      auto edge = RegisterBestCandidate(store, session, pending[i].vertex_id, proposals[i],
                                        options, &tallies[i]);
      if (edge.ok()) registered[i] = std::move(*edge);
      status = edge.status();
    }
    std::lock_guard<std::mutex> lock(progress_mutex);
    if (progress) progress(MergeStage::kLoops, static_cast<double>(done++) / pending.size());
    return status;
  }));
  diagnostics->seconds.loop_registration += watch.Seconds();
  for (size_t i = 0; i < pending.size(); ++i) {
    diagnostics->loop_registrations_attempted += tallies[i].attempted;
    diagnostics->loop_registrations_accepted += tallies[i].accepted;
    for (const auto& [name, count] : tallies[i].failures) {
      diagnostics->loop_registration_failures[name] += count;
    }
    if (!registered[i]) continue;
    if (AgreesWithOdometry(*registered[i], poses, path, o)) {
      loops.push_back(std::move(*registered[i]));
    } else {
      ++diagnostics->loops_inconsistent;
    }
  }
  diagnostics->loop_edges_added = static_cast<int>(loops.size());
  if (progress) progress(MergeStage::kLoops, 1.0);
  return loops;
}

}  // namespace exomap::core::merge
