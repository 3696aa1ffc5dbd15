#include "core/merge/merge_candidates.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <mutex>

#include "core/common/parallel.h"
#include "core/common/stopwatch.h"
#include "core/merge/keyframe_blobs.h"

namespace exomap::core::merge {
using registration::PinholeCamera;

Matrix6d InflatedCovariance(const Matrix6d& covariance, double scale,
                            double min_translation_sigma, double min_rotation_sigma) {
  Matrix6d floor = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) {
    const double s = i < 3 ? min_translation_sigma : min_rotation_sigma;
    floor(i, i) = s * s;
  }
  Matrix6d c = 0.5 * (covariance + covariance.transpose()) * scale;
  if (!c.allFinite()) c = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) c(i, i) = std::max(c(i, i), floor(i, i));
  Eigen::LDLT<Matrix6d> ldlt(c);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || ldlt.vectorD().minCoeff() <= 0) {
    return floor;
  }
  return c;
}

Matrix6d InflatedInformation(const Matrix6d& covariance, const MergeOptions& options) {
  const Matrix6d c = InflatedCovariance(covariance, options.covariance_scale,
                                        options.min_translation_sigma, options.min_rotation_sigma);
  Matrix6d information = c.ldlt().solve(Matrix6d::Identity());
  return 0.5 * (information + information.transpose());
}

namespace {

void Count(const registration::RegistrationResult& attempt, RegistrationTally* tally) {
  ++tally->attempted;
  if (attempt.ok()) {
    ++tally->accepted;
  } else {
    ++tally->failures[registration::RegistrationFailureName(attempt.failure)];
  }
}

}  // namespace

StatusOr<std::optional<InterSessionEdge>> RegisterBestCandidate(
    SessionStore& store, const SessionHeader& query, int64_t query_vertex,
    const std::vector<CandidateRef>& candidates, const MergeOptions& options,
    RegistrationTally* tally) {
  const PinholeCamera query_camera = PinholeCamera::FromCalibration(query.camera);
  std::optional<registration::ImageFeatures> query_features;  // loaded with the first candidate
  std::optional<RegistrationKeyframe> winner;
  registration::RegistrationResult best;
  for (const CandidateRef& ref : candidates) {
    if (winner && options.enough_inliers > 0 && best.inliers >= options.enough_inliers) break;
    RegistrationKeyframe candidate;
    auto loaded = LoadRegistrationKeyframe(store, ref.header->id, ref.vertex_id,
                                           ref.header->camera, &candidate);
    if (!loaded.ok()) return loaded.status();
    if (!*loaded) continue;
    ++tally->candidates;
    if (!query_features) {
      auto features = LoadSiftFeatures(store, query.id, query_vertex);
      if (!features.ok()) return features.status();
      query_features = std::move(*features);
    }
    registration::RegistrationResult attempt =
        registration::Register(*query_features, query_camera, candidate.features, candidate.depth,
                               candidate.camera, options.registration);
    Count(attempt, tally);
    if (attempt.ok() && (!winner || attempt.inliers > best.inliers)) {
      best = std::move(attempt);
      winner = std::move(candidate);
    }
  }
  if (!winner) return std::optional<InterSessionEdge>();
  InterSessionEdge edge;
  edge.from_session = winner->session_id;
  edge.from_vertex = winner->vertex_id;
  edge.to_session = query.id;
  edge.to_vertex = query_vertex;
  edge.T_from_to = Pose::FromIsometry(best.T_base);
  edge.information = InflatedInformation(best.covariance_base, options);
  edge.inliers = best.inliers;
  return std::optional<InterSessionEdge>(std::move(edge));
}

namespace {

// What registering one query keyframe found, kept per keyframe so that workers never share.
struct KeyframeRegistration {
  std::optional<InterSessionEdge> edge;
  RegistrationTally tally;
  int candidates_queried = 0;
  double seconds_recognition = 0;
};

Status RegisterKeyframe(SessionStore& store, const SessionHeader& query, const PendingKeyframe& kf,
                        const recognition::KeyframeDatabase& database,
                        const recognition::QueryFilter& filter,
                        const std::vector<std::string>& db_sessions,
                        const std::map<std::string, SessionHeader>& headers,
                        const MergeOptions& options, KeyframeRegistration* out) {
  const Stopwatch query_watch;
  auto results = database.Query(kf.bow, options.top_k, filter);
  out->seconds_recognition = query_watch.Seconds();
  if (!results.ok()) return results.status();
  std::vector<CandidateRef> candidates;
  for (const recognition::QueryResult& r : *results) {
    if (r.score < options.min_bow_score || r.session_index >= db_sessions.size()) continue;
    ++out->candidates_queried;
    const auto header = headers.find(db_sessions[r.session_index]);
    if (header == headers.end()) {
      return Internal("no header loaded for indexed session " + db_sessions[r.session_index]);
    }
    candidates.push_back({&header->second, r.vertex_id});
  }
  if (candidates.empty()) return Status::Ok();
  auto edge = RegisterBestCandidate(store, query, kf.vertex_id, candidates, options, &out->tally);
  if (!edge.ok()) return edge.status();
  out->edge = std::move(*edge);
  return Status::Ok();
}

}  // namespace

StatusOr<std::vector<InterSessionEdge>> FindInterSessionEdges(
    SessionStore& store, const SessionHeader& query, const std::vector<PendingKeyframe>& pending,
    const recognition::KeyframeDatabase& database, const std::vector<std::string>& db_sessions,
    const std::map<std::string, SessionHeader>& headers, const MergeOptions& options,
    MergeDiagnostics* diagnostics, const ProgressCallback& progress) {
  const auto filter = recognition::QueryFilter::InterSession(
      static_cast<uint32_t>(db_sessions.size()), /*earlier_only=*/true);
  std::vector<KeyframeRegistration> found(pending.size());
  std::mutex progress_mutex;
  size_t done = 0;
  EXOMAP_RETURN_IF_ERROR(ParallelFor(pending.size(), options.workers, [&](size_t i) {
    Status status = RegisterKeyframe(store, query, pending[i], database, filter, db_sessions,
                                     headers, options, &found[i]);
    std::lock_guard<std::mutex> lock(progress_mutex);
    if (progress) progress(MergeStage::kRegistration, static_cast<double>(done++) / pending.size());
    return status;
  }));
  std::vector<InterSessionEdge> edges;
  for (KeyframeRegistration& k : found) {
    diagnostics->seconds.recognition += k.seconds_recognition;
    diagnostics->candidates_queried += k.candidates_queried;
    diagnostics->registrations_attempted += k.tally.attempted;
    diagnostics->registrations_accepted += k.tally.accepted;
    for (const auto& [name, count] : k.tally.failures) {
      diagnostics->registration_failures[name] += count;
    }
    if (k.edge) edges.push_back(std::move(*k.edge));
  }
  if (progress) progress(MergeStage::kRegistration, 1.0);
  return edges;
}

}  // namespace exomap::core::merge
