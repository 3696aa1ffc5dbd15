#pragma once
// Stage 2 of a merge: BoW candidates among merged sessions for each new keyframe, SIFT + PnP
// registration of each, the best registration per keyframe as an inter-session edge.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/merge/map_merger.h"

namespace exomap::core::merge {

// A registration covariance made honest: cov * scale, then each diagonal entry raised to the
// sigma floors. Falls back to the floors alone when the result is not finite or not positive
// definite.
Matrix6d InflatedCovariance(const Matrix6d& covariance, double scale,
                            double min_translation_sigma, double min_rotation_sigma);

// The information matrix of a registration covariance after inflation: cov * scale, then
// each diagonal entry raised to the options' sigma floors, then inverted. Falls back to the
// floors alone when the covariance is not finite or not positive definite.
Matrix6d InflatedInformation(const Matrix6d& covariance, const MergeOptions& options);

// Counts of one kind of registration (inter-session candidates or intra-session loops).
struct RegistrationTally {
  int candidates = 0;                  // candidates loaded (both SIFT and depth blobs present)
  int attempted = 0;                   // candidate pairs registered
  int accepted = 0;                    // pairs that passed registration's checks
  std::map<std::string, int> failures;  // by RegistrationFailureName
};

// A keyframe to register a query against: its session's header and its vertex id.
struct CandidateRef {
  const SessionHeader* header = nullptr;
  int64_t vertex_id = 0;
};

// Registers the query vertex against the candidates in their order (SIFT + depth + PnP, one
// candidate's blobs loaded at a time) and returns the accepted registration with most inliers
// as an edge candidate -> query with inflated information, or nullopt when none was accepted.
// The search ends early once an accepted registration has options.enough_inliers (when > 0).
// Candidates without SIFT or depth blobs are skipped; other storage errors are returned.
StatusOr<std::optional<InterSessionEdge>> RegisterBestCandidate(
    SessionStore& store, const SessionHeader& query, int64_t query_vertex,
    const std::vector<CandidateRef>& candidates, const MergeOptions& options,
    RegistrationTally* tally);

// Registers every pending keyframe of `query` against its top-k BoW candidates among the
// indexed sessions (`db_sessions[i]` is database session index i, headers by id) and returns
// the best accepted registration per keyframe. Loads one keyframe's blobs at a time.
StatusOr<std::vector<InterSessionEdge>> FindInterSessionEdges(
    SessionStore& store, const SessionHeader& query, const std::vector<PendingKeyframe>& pending,
    const recognition::KeyframeDatabase& database, const std::vector<std::string>& db_sessions,
    const std::map<std::string, SessionHeader>& headers, const MergeOptions& options,
    MergeDiagnostics* diagnostics, const ProgressCallback& progress);

}  // namespace exomap::core::merge
