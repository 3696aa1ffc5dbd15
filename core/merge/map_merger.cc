#include "core/merge/map_merger.h"

#include <algorithm>

#include "core/common/stopwatch.h"
#include "core/merge/intra_session_loops.h"
#include "core/merge/merge_candidates.h"
#include "core/merge/merge_graph.h"
#include "core/recognition/bow_vector.h"

namespace exomap::core::merge {
namespace {

std::string DisconnectedReason(const MergeDiagnostics& d, size_t merged_sessions) {
  return "no keyframe registered against the " + std::to_string(merged_sessions) +
         " merged session(s): " + std::to_string(d.keyframes) + " keyframes, " +
         std::to_string(d.candidates_queried) + " BoW candidates, " +
         std::to_string(d.registrations_attempted) + " registrations attempted, none accepted";
}

}  // namespace

Status MapMerger::Rebuild(SessionStore& store, const MapState& state,
                          const recognition::Vocabulary& vocabulary) {
  database_.reset();
  sessions_.clear();
  vocabulary_ = std::make_shared<const recognition::Vocabulary>(vocabulary);
  if (vocabulary_->empty()) return InvalidArgument("the vocabulary has no words");
  auto database = std::make_shared<recognition::KeyframeDatabase>(vocabulary_->num_words());
  for (size_t i = 0; i < state.sessions.size(); ++i) {
    auto header = store.GetSessionHeader(state.sessions[i]);
    if (!header.ok()) return header.status();
    auto bows = LoadBowVectors(store, *header, nullptr);
    if (!bows.ok()) return bows.status();
    for (const PendingKeyframe& kf : *bows) {
      EXOMAP_RETURN_IF_ERROR(
          database->Add(static_cast<uint32_t>(i), kf.vertex_id, kf.timestamp, kf.bow));
    }
  }
  database_ = std::move(database);
  sessions_ = state.sessions;
  return Status::Ok();
}

Status MapMerger::Commit(const MergeResult& result) {
  if (!result.accepted) return FailedPrecondition("a rejected merge cannot be committed");
  if (!database_) return FailedPrecondition("the merger has no vocabulary: call Rebuild first");
  if (std::find(sessions_.begin(), sessions_.end(), result.session_id) != sessions_.end()) {
    return FailedPrecondition("session " + result.session_id + " is already indexed");
  }
  // A new database, not the shared one: localization may be reading the current one.
  const auto index = static_cast<uint32_t>(sessions_.size());
  auto next = std::make_shared<recognition::KeyframeDatabase>(*database_);
  for (const PendingKeyframe& kf : result.pending) {
    EXOMAP_RETURN_IF_ERROR(next->Add(index, kf.vertex_id, kf.timestamp, kf.bow));
  }
  database_ = std::move(next);
  sessions_.push_back(result.session_id);
  return Status::Ok();
}

StatusOr<std::vector<MapCandidate>> MapMerger::QueryCandidates(const recognition::BowVector& bow,
                                                               int top_k) const {
  if (!database_) return FailedPrecondition("the merger has no vocabulary: call Rebuild first");
  auto results = database_->Query(bow, top_k, recognition::QueryFilter::All());
  if (!results.ok()) return results.status();
  std::vector<MapCandidate> out;
  for (const recognition::QueryResult& r : *results) {
    out.push_back({sessions_.at(r.session_index), r.vertex_id, r.score});
  }
  return out;
}

StatusOr<MergeResult> MapMerger::Merge(SessionStore& store, const MapState& previous,
                                       const std::string& session_id, const MergeOptions& options,
                                       const ProgressCallback& progress) const {
  const Stopwatch since_start;
  if (!database_) return FailedPrecondition("the merger has no vocabulary: call Rebuild first");
  if (sessions_ != previous.sessions) {
    return FailedPrecondition("the keyframe index does not hold the sessions of map version " +
                              std::to_string(previous.version) + ": call Rebuild");
  }
  if (std::find(previous.sessions.begin(), previous.sessions.end(), session_id) !=
      previous.sessions.end()) {
    return AlreadyExists("session " + session_id + " is already merged");
  }
  if (options.top_k < 1) return InvalidArgument("top_k must be at least 1");
  std::string why;
  if (!options.pose_graph.IsValid(&why)) return InvalidArgument("pose-graph options: " + why);
  if (!options.registration.IsValid(&why)) return InvalidArgument("registration options: " + why);
  if (options.gauge != PartGauge::kWholeSession && options.gauge != PartGauge::kFirstVertex) {
    return InvalidArgument("gauge must be kWholeSession or kFirstVertex");
  }
  if (options.active_sessions < 0 || options.reached_sessions < 0) {
    return InvalidArgument("active_sessions and reached_sessions must be at least 0");
  }

  MergeResult result;
  result.session_id = session_id;
  result.state = previous;
  MergeDiagnostics& d = result.diagnostics;
  auto header = store.GetSessionHeader(session_id);
  if (!header.ok()) return header.status();
  if (header->vertices.empty())
    return InvalidArgument("session " + session_id + " has no vertices");
  d.keyframes = static_cast<int>(header->vertices.size());

  Stopwatch watch;
  auto features =
      ComputeKeyframeFeatures(store, session_id, vocabulary_.get(), options.features, progress);
  if (!features.ok()) return features.status();
  auto pending = LoadBowVectors(store, *header, &d.keyframes_without_bow);
  if (!pending.ok()) return pending.status();
  result.pending = std::move(*pending);
  d.seconds.features = watch.Seconds();

  auto loops = FindIntraSessionLoops(store, *header, result.pending, vocabulary_->num_words(),
                                     options, &d, progress);
  if (!loops.ok()) return loops.status();

  MapState next;
  next.version = previous.version + 1;
  next.sessions = previous.sessions;
  next.sessions.push_back(session_id);
  if (previous.sessions.empty()) {  // the first session defines the map frame
    watch.Restart();
    auto graph = OptimiseFirstSession(*header, *loops, options);
    if (!graph.ok()) return graph.status();
    d.seconds.pose_graph = watch.Seconds();
    d.optimised = graph->result.termination != PoseGraphTermination::kNotRun;
    d.pose_graph = graph->result;
    d.seconds.total = since_start.Seconds();
    if (!graph->accepted) {
      result.reason = graph->reason;
      result.session_state = SessionState::kRejected;
      result.session_reason = graph->reason;
      return result;
    }
    next.poses = std::move(graph->poses);
    next.inter_session_edges = std::move(*loops);
    result.accepted = true;
    result.state = std::move(next);
    result.session_state = SessionState::kMerged;
    if (progress) progress(MergeStage::kDone, 1.0);
    return result;
  }

  std::map<std::string, SessionHeader> headers;
  for (const std::string& id : previous.sessions) {
    auto h = store.GetSessionHeader(id);
    if (!h.ok()) return h.status();
    headers.emplace(id, std::move(*h));
  }
  headers.emplace(session_id, *header);

  watch.Restart();
  auto edges = FindInterSessionEdges(store, *header, result.pending, *database_, sessions_, headers,
                                     options, &d, progress);
  if (!edges.ok()) return edges.status();
  d.seconds.registration = watch.Seconds() - d.seconds.recognition;  // loading + PnP
  edges = KeepConsistentEdges(*edges, previous, *header, static_cast<int>(result.pending.size()),
                              options.consistency, &d.edges_inconsistent);
  if (!edges.ok()) return edges.status();
  for (const InterSessionEdge& e : options.extra_edges) edges->push_back(e);
  d.edges_added = static_cast<int>(edges->size());
  for (const InterSessionEdge& e : *edges) {
    d.total_inliers += e.inliers;
    d.max_inliers = std::max(d.max_inliers, e.inliers);
  }
  const bool has_inter_session_edges = !edges->empty();
  edges->insert(edges->end(), loops->begin(), loops->end());

  if (progress) progress(MergeStage::kOptimisation, 0.0);
  watch.Restart();
  auto graph = OptimiseMergedGraph(next.sessions, headers, previous, *edges, options);
  if (!graph.ok()) return graph.status();
  d.seconds.pose_graph = watch.Seconds();
  d.optimised = graph->accepted || graph->result.termination != PoseGraphTermination::kNotRun;
  d.pose_graph = graph->result;
  if (progress) progress(MergeStage::kOptimisation, 1.0);
  d.seconds.total = since_start.Seconds();
  if (!graph->accepted) {
    result.reason = graph->reason;
    result.session_state = SessionState::kRejected;
    result.session_reason = graph->reason;
    return result;
  }

  next.poses = std::move(graph->poses);
  next.inter_session_edges = previous.inter_session_edges;
  next.inter_session_edges.insert(next.inter_session_edges.end(), edges->begin(), edges->end());
  for (int s : graph->disconnected) next.disconnected.insert(next.sessions[s]);
  const MapFrameShift shift = MeasureMapFrameShift(previous, next);
  d.anchor_shift_m = shift.anchor_m;
  d.anchor_shift_rad = shift.anchor_rad;
  d.map_frame_shift_m = shift.rigid_m;
  d.map_frame_shift_rad = shift.rigid_rad;
  for (const std::string& id : previous.disconnected) {
    if (!next.disconnected.count(id)) result.linked_sessions.push_back(id);
  }
  result.accepted = true;
  if (next.disconnected.count(session_id)) {
    result.session_state = SessionState::kDisconnected;
    result.session_reason =
        !has_inter_session_edges ? DisconnectedReason(d, previous.sessions.size())
                       : "linked only to sessions that are themselves not linked to the map";
  } else {
    result.session_state = SessionState::kMerged;
  }
  result.state = std::move(next);
  if (progress) progress(MergeStage::kDone, 1.0);
  return result;
}

}  // namespace exomap::core::merge
