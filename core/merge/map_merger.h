#pragma once
// The merge pipeline (paper Sec. III-B, eq. 1): a new session's keyframes are matched by
// BoW against every merged session's keyframes, the top candidates registered by SIFT + PnP,
// the best per keyframe kept as an inter-session edge when it is consistent with the others
// (EdgeConsistencyOptions), loop proposals within the session registered the same way
// (IntraSessionLoopOptions), and the pose graph of all merged sessions re-optimised. Merge never mutates the merger; Commit adds the session to the
// keyframe index once the caller has stored the new map version.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/merge/keyframe_blobs.h"
#include "core/merge/keyframe_features.h"
#include "core/merge/map_state.h"
#include "core/pose_graph/multi_session.h"
#include "core/pose_graph/pose_graph.h"
#include "core/recognition/keyframe_database.h"
#include "core/recognition/vocabulary.h"
#include "core/registration/pnp_registration.h"
#include "core/store/session_store.h"

namespace exomap::core::merge {

// How far a measured relative pose may disagree with a session's own uploaded poses, given
// the path (s metres) odometry travelled between the two vertices: translation within
// translation + translation_per_metre * s, rotation within rotation + rotation_per_metre * s.
struct DriftGate {
  double translation = 0.3;  // metres
  double translation_per_metre = 0.1;
  double rotation = 0.1;  // radians
  double rotation_per_metre = 0.01;

  // True when the disagreement `d` (odometry⁻¹ · measured) is within the gate after s metres.
  bool Admits(const Eigen::Isometry3d& d, double s) const;
};

// Loop proposals within the merged session (paper Sec. III-B, "intra-session"): each
// keyframe is queried against the session's own earlier keyframes, temporal neighbours
// skipped, and the best registration becomes a loop edge (Cauchy-robust when
// PoseGraphOptions::robust_loop) kept in MapState::inter_session_edges with both ends in
// the session.
struct IntraSessionLoopOptions {
  bool enabled = true;
  int top_k = 3;              // BoW candidates registered per keyframe
  float min_bow_score = 0;    // candidates scoring below are not registered
  double min_time_gap_s = 10;  // a candidate is more than this many seconds away...
  int64_t min_vertex_gap = 10;  // ...and more than this many vertex ids away
  // A loop must agree with the session's uploaded poses within what odometry can drift
  // over the path between its vertices; rejects places that merely look alike.
  DriftGate odometry_gate;
};

// Pairwise consistency of a merge's registered inter-session edges into one part of the
// map: two edges p1->q1 and p2->q2 agree when the map's T_p1_p2 and the new session's own
// T_q1_q2 close the loop p1 q1 q2 p2 within `gate` (s = path between q1 and q2). The edge
// most others agree with wins and only those agreeing with it are kept, so a cluster of
// look-alike places does not pull the session away from the true one. A part of the map
// that fewer agreeing edges reach than SupportNeeded gets none of them: one or two
// registrations of a small, far region can agree by chance (7 m off in the simulator's
// `human` scenario), and the session is better left disconnected there until a later
// session links it.
//
// A session yields at most one registered edge per keyframe with a BoW vector, so one with
// fewer such keyframes than min_support could never merge. For it the support needed is
// all it can give (never below short_session_support), and its edges must agree within the
// stricter short_session_gate: fewer chances to agree, each one harder to meet by chance.
// A session with at least min_support registrable keyframes is judged exactly as before.
struct EdgeConsistencyOptions {
  bool enabled = true;
  DriftGate gate{0.5, 0.1, 0.15, 0.01};
  int min_support = 3;
  int short_session_support = 2;  // a one-keyframe session never merges on registration
  DriftGate short_session_gate{0.15, 0.05, 0.05, 0.01};

  // Agreeing edges a part of the map needs from a session with `registrable_keyframes`
  // keyframes that have a BoW vector: min_support, lowered to registrable_keyframes when
  // that is fewer, but never below short_session_support (nor min_support, if smaller).
  int SupportNeeded(int registrable_keyframes) const;
  // The gate two such edges must agree within: short_session_gate when SupportNeeded is
  // below min_support, `gate` otherwise.
  const DriftGate& GateFor(int registrable_keyframes) const;
};

// How a session is merged. Defaults follow the paper and the stages' own defaults.
struct MergeOptions {
  FeatureOptions features;  // used when the session's feature blobs are still missing
  int top_k = 5;            // BoW candidates registered per keyframe
  // A keyframe's candidates are registered in BoW score order; once one is accepted with at
  // least this many inliers the rest are not tried (0: register all top_k, keep the most
  // inliers). Most of a merge is SIFT matching, and on a well-covered map the first candidate
  // is usually good: at 60 a 10-walk exo map took half the registrations, same ATE.
  int enough_inliers = 60;
  float min_bow_score = 0;  // candidates scoring below are not registered
  registration::RegistrationOptions registration;
  // An edge's covariance is the registration's (calibrated there: RegistrationOptions::
  // pixel_variance_scale) times covariance_scale, its diagonal then raised to these floors,
  // so that no edge claims to know more than 2 mm / 0.03 degrees. Before the calibration the
  // merge used 25 and 0.02 m / 0.0087 rad on the uncalibrated covariance (pixel_variance_scale
  // 1, min_pixel_stddev 0), which was under-confident by 10-60x on simulated pairs
  // (docs/benchmarks.md, "Registration covariance").
  double covariance_scale = 1.0;
  double min_translation_sigma = 0.002;  // metres
  double min_rotation_sigma = 0.0005;    // radians (0.03 degrees)
  IntraSessionLoopOptions loops;
  EdgeConsistencyOptions consistency;  // applies to registered edges, not extra_edges
  PoseGraphOptions pose_graph;
  // What holds the map frame: only the first session's first vertex, so that later
  // sessions' loop closures correct the first walk too while the map frame stays where the
  // walk began (MergeDiagnostics::anchor_shift_m is 0), or the first session whole (its drift
  // is never corrected and later sessions are bent to it; planning demo ATE 0.049 m against
  // 0.037 m, docs/benchmarks.md). Disconnected parts are held the same way by their own
  // first session.
  PartGauge gauge = PartGauge::kFirstVertex;
  DisplacementLimits displacement;  // how far earlier sessions may move in one merge
  // Only the newest `active_sessions` sessions of the map frame (and parts not yet linked to
  // it) move in a merge's optimisation; older ones are held where they are, as RTAB-Map's
  // working memory does. This bounds what a merge re-optimises and, above all, which
  // sessions' volumetric maps it moves (core/pipeline/map_layers.h), so the cost of a merge
  // stays flat as walks accumulate. 0 optimises every session (the paper's full graph).
  int active_sessions = 0;
  // Besides the newest active_sessions, up to this many older map-frame sessions that the
  // merge's new inter-session edges reach move too (those most edges reach; ties: the
  // newer), so a walk corrects the earlier walks of the same places however old they are.
  // It bounds what the optimisation moves, not the layers' cost: a moved session older than
  // the window makes the settled layer fold again from nothing (core/pipeline/map_layers.h),
  // whose cost grows with history, so it is 0 (none) until the layers can fold from the
  // oldest moved session. Replayed on 20 exo walks it did no better than a window of 5.
  int reached_sessions = 0;
  // Query keyframes registered at once (0: one per core). The edges do not depend on it.
  int workers = 0;
  // Constraints added to this merge as if registration had found them (manual constraints,
  // tests); to_session must be the merged session, from_session a merged one.
  std::vector<InterSessionEdge> extra_edges;
};

// Wall-clock seconds per stage of one merge: feature blobs (computed or loaded), BoW
// queries against the map, inter-session registration (blob loading, SIFT matching, PnP),
// intra-session loops (their BoW queries in loop_recognition, their registration in
// loop_registration), pose-graph build + optimisation.
struct MergeTimings {
  double features = 0, recognition = 0, registration = 0, pose_graph = 0, total = 0;
  double loop_recognition = 0, loop_registration = 0;
};

// What one merge did, for logs, progress displays and benchmarks.
struct MergeDiagnostics {
  int keyframes = 0;                       // vertices of the new session
  int keyframes_without_bow = 0;           // vertices with no BoW vector (no image or features)
  int candidates_queried = 0;              // BoW candidates returned over all keyframes
  int registrations_attempted = 0;         // candidate pairs registered
  int registrations_accepted = 0;          // pairs that passed registration's checks
  int edges_added = 0;                     // new inter-session edges (best per keyframe, + extra)
  int edges_inconsistent = 0;              // registered edges dropped by EdgeConsistencyOptions
  int total_inliers = 0, max_inliers = 0;  // over the new edges
  std::map<std::string, int> registration_failures;  // by RegistrationFailureName
  // Intra-session loop proposals (IntraSessionLoopOptions).
  int loop_candidates_queried = 0;       // BoW candidates within the session
  int loop_registrations_attempted = 0;  // candidate pairs registered
  int loop_registrations_accepted = 0;   // pairs that passed registration's checks
  int loop_edges_added = 0;              // new loop edges (best per keyframe)
  int loops_inconsistent = 0;            // accepted registrations refused by the odometry gate
  std::map<std::string, int> loop_registration_failures;  // by RegistrationFailureName
  bool optimised = false;
  PoseGraphResult pose_graph;
  // How far this merge moved the map frame under a controller holding poses in it
  // (MeasureMapFrameShift): the anchor (the first session's first vertex), and the best
  // rigid motion of the first session's vertices, taken at the anchor. 0 on a first merge.
  double anchor_shift_m = 0, anchor_shift_rad = 0;
  double map_frame_shift_m = 0, map_frame_shift_rad = 0;
  MergeTimings seconds;
};

// The outcome of Merge. When not accepted, `state` is the previous state unchanged.
struct MergeResult {
  std::string session_id;
  bool accepted = false;
  std::string reason;  // why rejected; empty when accepted
  MapState state;      // the new map state (version = previous.version + 1) when accepted
  // kMerged, kDisconnected (accepted but linked to no chain to the map) or kRejected.
  SessionState session_state = SessionState::kRejected;
  std::string session_reason;                // why disconnected or rejected
  std::vector<std::string> linked_sessions;  // formerly disconnected sessions now linked
  MergeDiagnostics diagnostics;
  std::vector<PendingKeyframe> pending;  // the session's keyframes for Commit (BoW vectors)
};

// One place-recognition candidate in a merged session.
struct MapCandidate {
  std::string session_id;
  int64_t vertex_id = 0;
  float score = 0;
};

// Holds the vocabulary and the keyframe database of every merged session. Merge and
// QueryCandidates are const and may run concurrently; Rebuild and Commit need exclusive use.
class MapMerger {
 public:
  // An empty merger; Rebuild must give it a vocabulary before Merge.
  MapMerger() = default;

  // Replaces the vocabulary and re-indexes every session of `state` from its stored BoW
  // blobs (daemon start, rollback, retraining). NotFound/FailedPrecondition when a keyframe
  // with a colour image has no BoW blob; on error the merger is left empty.
  Status Rebuild(SessionStore& store, const MapState& state,
                 const recognition::Vocabulary& vocabulary);

  // Merges one stored session into `previous`; does not modify the merger. Computes the
  // session's missing feature blobs first. A non-ok status means the merge could not be
  // attempted (bad input, storage error); a merge that was attempted and refused returns
  // a result with accepted = false.
  StatusOr<MergeResult> Merge(SessionStore& store, const MapState& previous,
                              const std::string& session_id, const MergeOptions& options = {},
                              const ProgressCallback& progress = nullptr) const;

  // Indexes an accepted result's keyframes so later merges find them. FailedPrecondition
  // when the result was not accepted or its session is already indexed.
  Status Commit(const MergeResult& result);

  // Up to top_k indexed keyframes most similar to `bow`, best first.
  StatusOr<std::vector<MapCandidate>> QueryCandidates(const recognition::BowVector& bow,
                                                      int top_k) const;

  // The sessions indexed, in merge order (equal to the committed MapState::sessions).
  const std::vector<std::string>& indexed_sessions() const { return sessions_; }
  const recognition::Vocabulary& vocabulary() const { return *vocabulary_; }
  // The vocabulary and the keyframe index as they are now, for readers on other threads
  // (localization): Rebuild and Commit replace them and never modify what was shared.
  std::shared_ptr<const recognition::Vocabulary> shared_vocabulary() const { return vocabulary_; }
  std::shared_ptr<const recognition::KeyframeDatabase> shared_database() const {
    return database_;
  }
  // Keyframes indexed.
  size_t indexed_keyframes() const { return database_ ? database_->size() : 0; }

 private:
  std::shared_ptr<const recognition::Vocabulary> vocabulary_ =
      std::make_shared<const recognition::Vocabulary>();
  std::shared_ptr<const recognition::KeyframeDatabase> database_;
  std::vector<std::string> sessions_;  // database session index -> session id
};

}  // namespace exomap::core::merge
