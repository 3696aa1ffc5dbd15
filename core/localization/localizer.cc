#include "core/localization/localizer.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <optional>

#include "core/common/parallel.h"
#include "core/merge/keyframe_blobs.h"
#include "core/merge/merge_candidates.h"
#include "core/registration/pose_refinement.h"

namespace exomap::core::localization {
namespace {

using registration::PinholeCamera;

bool IsFinite(const Eigen::Isometry3d& T) { return T.matrix().allFinite(); }

bool IsRotation(const Eigen::Matrix3d& R) {
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
         std::abs(R.determinant() - 1.0) < 1e-6;
}

// The map-frame candidates of one query's BoW vector: indexed keyframes of sessions whose
// poses are in the map frame (disconnected ones are not), best score first.
StatusOr<std::vector<MapVertexKey>> PlaceCandidates(const recognition::BowVector& bow,
                                                    const LocalizationIndex& index,
                                                    const MapState& state,
                                                    const LocalizeOptions& options) {
  // Ask for more than top_k: some answers may be in disconnected sessions.
  auto results = index.database->Query(bow, options.top_k * 2, recognition::QueryFilter::All());
  if (!results.ok()) return results.status();
  std::vector<MapVertexKey> out;
  for (const recognition::QueryResult& r : *results) {
    if (static_cast<int>(out.size()) >= options.top_k) break;
    if (r.score < options.min_bow_score || r.session_index >= index.sessions.size()) continue;
    const std::string& session = index.sessions[r.session_index];
    if (state.disconnected.count(session)) continue;
    if (!state.poses.count({session, r.vertex_id})) continue;
    out.push_back({session, r.vertex_id});
  }
  return out;
}

// The hypothesis an accepted registration gives: T_map_odom = T_map_bp * T_bp_bq * T_odom_bq^-1.
PoseHypothesis ToHypothesis(const registration::RegistrationResult& r, const MapVertexKey& key,
                            const Pose& T_map_bp, const QueryKeyframe& query, int query_index,
                            const LocalizeOptions& options) {
  PoseHypothesis h;
  h.query_index = query_index;
  h.session_id = key.first;
  h.vertex_id = key.second;
  h.inliers = r.inliers;
  h.odom_position = query.T_odom_base.translation();
  const Eigen::Isometry3d T_map_bq = T_map_bp.ToIsometry() * r.T_base;
  h.T_map_odom = T_map_bq * query.T_odom_base.inverse();
  const Matrix6d base_covariance =
      merge::InflatedCovariance(r.covariance_base, options.covariance_scale,
                                options.min_translation_sigma, options.min_rotation_sigma);
  const Matrix6d Ad = registration::RightPerturbationAdjoint(query.T_odom_base);
  h.covariance = Ad * base_covariance * Ad.transpose();
  return h;
}

// The candidates of `pending` still worth registering: all of them while the registrations
// so far (found) do not fuse into an answer for this query keyframe alone; once they do,
// only those farther than same_place_radius from that answer's base position (see
// LocalizeOptions::registrations_per_round).
std::vector<size_t> StillToRegister(const std::vector<size_t>& pending,
                                    const std::vector<std::optional<PoseHypothesis>>& found,
                                    const std::vector<MapVertexKey>& places,
                                    const QueryKeyframe& query, const MapState& state,
                                    const LocalizeOptions& options) {
  std::vector<PoseHypothesis> so_far;
  for (const auto& h : found) {
    if (h) so_far.push_back(*h);
  }
  if (so_far.empty()) return pending;
  const FusedPose fused = FuseHypotheses(so_far, 1, options.fusion);
  if (!fused.ok()) return pending;
  const Eigen::Vector3d here = (fused.T_map_odom * query.T_odom_base).translation();
  std::vector<size_t> elsewhere;
  for (size_t i : pending) {
    const Eigen::Vector3d there = state.poses.at(places[i]).ToIsometry().translation();
    if ((there - here).norm() > options.same_place_radius) elsewhere.push_back(i);
  }
  return elsewhere;
}

}  // namespace

const char* LocalizeFailureName(LocalizeFailure failure) {
  switch (failure) {
    case LocalizeFailure::kNone:
      return "none";
    case LocalizeFailure::kNoPlaceCandidate:
      return "no_place_candidate";
    case LocalizeFailure::kTooFewInliers:
      return "too_few_inliers";
    case LocalizeFailure::kAmbiguous:
      return "ambiguous";
  }
  return "unknown";
}

Status LocalizeOptions::Validate() const {
  std::string error;
  if (!sift.IsValid(&error)) return InvalidArgument("localize: " + error);
  if (!registration.IsValid(&error)) return InvalidArgument("localize: " + error);
  if (top_k < 1) return InvalidArgument("localize: top_k must be >= 1");
  if (registrations_per_round < 1) {
    return InvalidArgument("localize: registrations_per_round must be >= 1");
  }
  if (!(same_place_radius >= 0)) return InvalidArgument("localize: same_place_radius must be >= 0");
  if (max_keyframes < 1) return InvalidArgument("localize: max_keyframes must be >= 1");
  if (!(covariance_scale > 0) || !(min_translation_sigma > 0) || !(min_rotation_sigma > 0)) {
    return InvalidArgument("localize: covariance_scale and the sigma floors must be positive");
  }
  return fusion.Validate();
}

Status ValidateQueryKeyframe(const QueryKeyframe& k, int index) {
  const std::string what = "keyframe " + std::to_string(index);
  const CameraCalibration& c = k.camera;
  if (c.width <= 0 || c.height <= 0 || !(c.fx > 0) || !(c.fy > 0) || !std::isfinite(c.fx) ||
      !std::isfinite(c.fy) || !std::isfinite(c.cx) || !std::isfinite(c.cy)) {
    return InvalidArgument(what + ": the camera needs a positive size and finite positive focal "
                           "lengths");
  }
  if (k.grey.empty()) return InvalidArgument(what + ": no image");
  if (k.grey.type() != CV_8UC1) return InvalidArgument(what + ": the image must be 8-bit grey");
  if (k.grey.cols != c.width || k.grey.rows != c.height) {
    return InvalidArgument(what + ": the image is " + std::to_string(k.grey.cols) + "x" +
                           std::to_string(k.grey.rows) + " but the camera says " +
                           std::to_string(c.width) + "x" + std::to_string(c.height));
  }
  if (!IsFinite(k.T_odom_base) || !IsRotation(k.T_odom_base.rotation())) {
    return InvalidArgument(what + ": the odometry pose is not finite or not a rotation");
  }
  const Eigen::Isometry3d camera = c.T_base_camera.ToIsometry();
  if (!IsFinite(camera) || !IsRotation(camera.rotation())) {
    return InvalidArgument(what + ": the camera's T_base_camera is not a finite rigid pose");
  }
  return Status::Ok();
}

StatusOr<std::vector<PoseHypothesis>> HypothesesOf(const QueryKeyframe& query, int query_index,
                                                   const LocalizationIndex& index,
                                                   const MapState& state, SessionStore& store,
                                                   const LocalizeOptions& options,
                                                   int* candidates) {
  std::vector<PoseHypothesis> out;
  // SIFT of the query runs on its own thread while recognition finds the candidates and the
  // workers load them (a feature blob and a depth PNG each); each worker then registers its
  // candidate once the query's features are there.
  std::shared_future<StatusOr<registration::ImageFeatures>> sift_future =
      std::async(std::launch::async,
                 [&] { return registration::ExtractSift(query.grey, options.sift); })
          .share();
  auto orb = recognition::ExtractOrb(query.grey, options.orb);
  if (!orb.ok()) return orb.status();
  if (orb->descriptors.empty()) return out;
  auto bow = index.vocabulary->Transform(orb->descriptors);
  if (!bow.ok()) return bow.status();
  auto places = PlaceCandidates(*bow, index, state, options);
  if (!places.ok()) return places.status();
  if (places->empty()) return out;
  const PinholeCamera query_camera = PinholeCamera::FromCalibration(query.camera);

  std::vector<std::optional<PoseHypothesis>> found(places->size());
  const auto register_candidate = [&](size_t i) -> Status {
    const MapVertexKey& key = (*places)[i];
    const auto camera = index.cameras.find(key.first);
    if (camera == index.cameras.end()) return Status::Ok();
    merge::RegistrationKeyframe candidate;
    auto loaded =
        merge::LoadRegistrationKeyframe(store, key.first, key.second, camera->second, &candidate);
    if (!loaded.ok()) return loaded.status();
    if (!*loaded) return Status::Ok();
    const StatusOr<registration::ImageFeatures>& sift = sift_future.get();
    if (!sift.ok()) return sift.status();
    const registration::RegistrationResult r =
        registration::Register(*sift, query_camera, candidate.features, candidate.depth,
                               candidate.camera, options.registration);
    if (r.ok()) found[i] = ToHypothesis(r, key, state.poses.at(key), query, query_index, options);
    return Status::Ok();
  };
  const size_t round = static_cast<size_t>(std::max(1, options.registrations_per_round));
  std::vector<size_t> pending(places->size());
  for (size_t i = 0; i < pending.size(); ++i) pending[i] = i;  // BoW score order
  while (!pending.empty()) {
    const std::vector<size_t> now(pending.begin(),
                                  pending.begin() + std::min(round, pending.size()));
    pending.erase(pending.begin(), pending.begin() + now.size());
    *candidates += static_cast<int>(now.size());
    EXOMAP_RETURN_IF_ERROR(ParallelFor(now.size(), options.workers,
                                       [&](size_t i) { return register_candidate(now[i]); }));
    pending = StillToRegister(pending, found, *places, query, state, options);
  }
  // A query whose SIFT failed fails, whether or not a candidate was registered.
  if (!sift_future.get().ok()) return sift_future.get().status();
  for (auto& h : found) {
    if (h) out.push_back(std::move(*h));
  }
  return out;
}

Localization Conclude(std::vector<PoseHypothesis> hypotheses, int keyframes_queried,
                      int candidates, const Eigen::Isometry3d& T_odom_newest,
                      const LocalizeOptions& options) {
  for (PoseHypothesis& h : hypotheses) {
    h.distance_to_newest = (h.odom_position - T_odom_newest.translation()).norm();
  }
  Localization out;
  out.candidates = candidates;
  out.registrations_accepted = static_cast<int>(hypotheses.size());
  if (candidates == 0) {
    out.failure = LocalizeFailure::kNoPlaceCandidate;
    out.reason = "no map keyframe looks like the query (no place candidate)";
    return out;
  }
  const FusedPose fused = FuseHypotheses(hypotheses, keyframes_queried, options.fusion);
  if (!fused.ok()) {
    out.failure = fused.failure == FusionFailure::kAmbiguous ? LocalizeFailure::kAmbiguous
                                                            : LocalizeFailure::kTooFewInliers;
    out.reason = hypotheses.empty()
                     ? "no registration against the " + std::to_string(candidates) +
                           " place candidates had enough inliers"
                     : fused.reason;
    return out;
  }
  out.failure = LocalizeFailure::kNone;
  out.T_map_odom = fused.T_map_odom;
  out.odom_covariance = fused.covariance;
  out.T_map_base = fused.T_map_odom * T_odom_newest;
  const Matrix6d Ad = registration::RightPerturbationAdjoint(T_odom_newest.inverse());
  out.covariance = Ad * fused.covariance * Ad.transpose();
  out.inliers = fused.inliers;
  for (int i : fused.members) {
    const PoseHypothesis& h = hypotheses[i];
    out.matches.push_back({h.query_index, h.session_id, h.vertex_id, h.inliers});
  }
  return out;
}

StatusOr<Localization> Localize(const std::vector<QueryKeyframe>& keyframes,
                                const LocalizationIndex& index, const MapState& state,
                                SessionStore& store, const LocalizeOptions& options) {
  if (keyframes.empty()) return InvalidArgument("the request holds no keyframe");
  if (static_cast<int>(keyframes.size()) > options.max_keyframes) {
    return ResourceExhausted("the request holds " + std::to_string(keyframes.size()) +
                             " keyframes; at most " + std::to_string(options.max_keyframes) +
                             " are localized at once (send fewer, or stream them with "
                             "TrackSession)");
  }
  for (size_t i = 0; i < keyframes.size(); ++i) {
    EXOMAP_RETURN_IF_ERROR(ValidateQueryKeyframe(keyframes[i], static_cast<int>(i)));
  }
  if (index.empty()) return FailedPrecondition("the map has no keyframe index yet");
  std::vector<PoseHypothesis> hypotheses;
  int candidates = 0;
  for (size_t i = 0; i < keyframes.size(); ++i) {
    auto found = HypothesesOf(keyframes[i], static_cast<int>(i), index, state, store, options,
                              &candidates);
    if (!found.ok()) return found.status();
    hypotheses.insert(hypotheses.end(), found->begin(), found->end());
  }
  return Conclude(hypotheses, static_cast<int>(keyframes.size()), candidates,
                  keyframes.back().T_odom_base, options);
}

}  // namespace exomap::core::localization
