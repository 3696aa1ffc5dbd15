#pragma once
// Where am I? Relocalisation of query keyframes in the lifelong map, with the merge's own
// place recognition (ORB bag of words against the keyframe index) and registration (SIFT +
// PnP-RANSAC against the map keyframes' depth). Read-only: the map is never modified.
//
// Frames: map (the lifelong map's frame), odom (the exoskeleton's own odometry frame, in
// which the query keyframes' relative poses are given), base (the body), camera. The answer
// is T_map_odom and the newest keyframe's T_map_base (docs/localization.md).

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/localization/pose_fusion.h"
#include "core/merge/map_state.h"
#include "core/recognition/keyframe_database.h"
#include "core/recognition/orb_features.h"
#include "core/recognition/vocabulary.h"
#include "core/registration/features.h"
#include "core/registration/pnp_registration.h"
#include "core/store/session_store.h"

namespace exomap::core::localization {

// What a localizer searches: the merge's vocabulary and keyframe index at one map version,
// and the camera of each indexed session. Immutable once built; shared by queries.
struct LocalizationIndex {
  std::shared_ptr<const recognition::Vocabulary> vocabulary;
  std::shared_ptr<const recognition::KeyframeDatabase> database;
  std::vector<std::string> sessions;                 // database session index -> session id
  std::map<std::string, CameraCalibration> cameras;  // of every indexed session

  bool empty() const { return !vocabulary || !database || sessions.empty(); }
};

// One keyframe as the exoskeleton sees it now.
struct QueryKeyframe {
  cv::Mat grey;  // 8-bit, undistorted (pinhole) image
  CameraCalibration camera;
  // The base's pose in the exoskeleton's odometry frame; identity for a lone keyframe.
  Eigen::Isometry3d T_odom_base = Eigen::Isometry3d::Identity();
};

// The SIFT options of a query keyframe: the merge's, without the doubled first octave.
inline registration::SiftOptions QuerySiftOptions() {
  registration::SiftOptions options;
  options.upsample_first_octave = false;
  return options;
}

// How queries are answered. The defaults keep wrong answers rare (docs/localization.md).
struct LocalizeOptions {
  recognition::OrbOptions orb;
  // A query's SIFT skips OpenCV's doubled first octave: about 4x faster (the longest step
  // of a query), still matched against the map's full-scale features (docs/localization.md).
  registration::SiftOptions sift = QuerySiftOptions();
  registration::RegistrationOptions registration;
  int top_k = 5;              // BoW candidates registered per query keyframe
  // A keyframe's candidates are registered this many at a time, in BoW score order. Once
  // the registrations so far fuse into an answer (FuseHypotheses on this keyframe alone),
  // the remaining candidates within same_place_radius of it are skipped: they show the
  // same place, so they could confirm the answer but not offer a rival one. Candidates
  // elsewhere are always registered, so look-alike places are still weighed. Most of a
  // query is SIFT matching, and on a well-covered map the first two candidates usually
  // agree (docs/localization.md).
  int registrations_per_round = 2;
  double same_place_radius = 3.0;  // metres between a candidate's map pose and the answer
  float min_bow_score = 0;    // candidates below are not registered
  int max_keyframes = 32;     // more query keyframes in one request: RESOURCE_EXHAUSTED
  // The registration covariance (calibrated there: RegistrationOptions::
  // pixel_variance_scale) is scaled, then its diagonal raised to these floors, as the merge
  // does for its edges (MergeOptions, same defaults).
  double covariance_scale = 1.0;
  double min_translation_sigma = 0.002;  // metres
  double min_rotation_sigma = 0.0005;    // radians
  FusionOptions fusion;
  int workers = 0;  // candidate registrations at once (0: one per core)

  Status Validate() const;
};

// Why a query has no answer.
enum class LocalizeFailure { kNone, kNoPlaceCandidate, kTooFewInliers, kAmbiguous };

// Returns "none", "no_place_candidate", "too_few_inliers", "ambiguous".
const char* LocalizeFailureName(LocalizeFailure failure);

// One accepted registration that supports the answer.
struct KeyframeMatch {
  int query_index = 0;
  std::string session_id;
  int64_t vertex_id = 0;
  int inliers = 0;
};

// The answer to a query.
struct Localization {
  LocalizeFailure failure = LocalizeFailure::kNoPlaceCandidate;
  std::string reason;  // for a person; empty when localized
  Eigen::Isometry3d T_map_odom = Eigen::Isometry3d::Identity();
  Matrix6d odom_covariance = Matrix6d::Zero();  // right perturbation of T_map_odom
  Eigen::Isometry3d T_map_base = Eigen::Isometry3d::Identity();  // the newest keyframe's
  Matrix6d covariance = Matrix6d::Zero();                        // right perturbation of it
  std::vector<KeyframeMatch> matches;  // the supporting registrations, most inliers first
  int inliers = 0;                     // summed over the matches
  int candidates = 0;                  // BoW candidates registered, over all keyframes
  int registrations_accepted = 0;      // of those, registrations that passed their checks
  bool localized() const { return failure == LocalizeFailure::kNone; }
};

// The hypotheses one query keyframe gives: its accepted registrations against its BoW
// candidates among the map-frame sessions of `state`, as T_map_odom. Adds the number of
// candidates registered to *candidates. Candidate blobs are read from `store`.
StatusOr<std::vector<PoseHypothesis>> HypothesesOf(const QueryKeyframe& query, int query_index,
                                                   const LocalizationIndex& index,
                                                   const MapState& state, SessionStore& store,
                                                   const LocalizeOptions& options,
                                                   int* candidates);

// Fuses the hypotheses into an answer for the newest keyframe (at T_odom_newest); each
// hypothesis's distance_to_newest is set from its odom_position here.
Localization Conclude(std::vector<PoseHypothesis> hypotheses, int keyframes_queried,
                      int candidates, const Eigen::Isometry3d& T_odom_newest,
                      const LocalizeOptions& options);

// Localizes the keyframes (the last one is "now") in the map of `state`. A non-ok status
// is bad input (InvalidArgument: empty request, bad image or camera, non-finite odometry;
// ResourceExhausted: more than max_keyframes) or a storage failure; a query that found
// nothing is an ok Localization with a failure and its reason.
StatusOr<Localization> Localize(const std::vector<QueryKeyframe>& keyframes,
                                const LocalizationIndex& index, const MapState& state,
                                SessionStore& store, const LocalizeOptions& options = {});

// Checks one query keyframe (image size against its camera, camera, odometry pose).
Status ValidateQueryKeyframe(const QueryKeyframe& keyframe, int index);

}  // namespace exomap::core::localization
