#pragma once
// Registration of a query keyframe against a candidate keyframe with depth (paper Sec. III-B):
// SIFT ratio-test matches, 3D points from the candidate's depth, PnP-RANSAC, then
// Gauss-Newton refinement whose Jacobian gives the relative pose's covariance.
//
// Frames and conventions (all transforms map points of the right-hand frame into the left):
//   T_candidate_query  = pose of the query camera in the candidate camera frame,
//   T_base             = T_bp_bq = T_base_camera(candidate) * T_candidate_query *
//                        T_base_camera(query)^-1 (the paper's T-hat(b_p, b_q)).
// Covariance: of a right perturbation delta = (x, y, z, rx, ry, rz) (metres, radians),
//   T_true = T_hat * (Exp(r), t), the ordering of core::Edge's information matrix.
//   It is k * max(sigma^2, s0^2) * (J^T J)^-1 with J the Jacobian of the inliers' query
//   reprojection residuals w.r.t. delta at the solution, sigma^2 = sum(r^2) / (2n - 6),
//   k = pixel_variance_scale and s0 = min_pixel_stddev (the calibration: see
//   RegistrationOptions), plus the candidate depth noise term when
//   depth_stddev_coefficient > 0. In base frames it is Ad(T_base_camera(query)) * C * Ad(...)^T.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/registration/camera.h"
#include "core/registration/features.h"
#include "core/session/session.h"

namespace exomap::core::registration {

// Options of Register(); defaults suit 640x480..752x480 keyframes.
struct RegistrationOptions {
  double ratio = 0.8;                // Lowe ratio test: best < ratio * second best
  bool cross_check = false;          // keep only mutual best matches (one more knn pass)
  int min_matches = 30;              // fewer matches with depth: rejected before RANSAC
  int min_inliers = 30;              // fewer final inliers: rejected
  double ransac_threshold_px = 2.0;  // RANSAC and final inlier reprojection threshold
  int ransac_iterations = 1000;
  double ransac_confidence = 0.999;
  double min_depth = 0.1;  // metres; candidate depths outside are ignored
  double max_depth = 20.0;
  double max_depth_step = 0.05;  // relative depth spread in the 3x3 window (edges dropped)
  int refine_iterations = 10;    // Gauss-Newton iterations per refinement round
  double min_inlier_area_fraction = 0.02;  // inliers' 2D bounding box / query image area
  double min_point_spread_ratio = 0.02;    // sqrt(l2/l1) of the 3D inliers' scatter
  double max_translation_stddev = 0.25;    // metres; larger: geometry is degenerate
  // Candidate depth noise sigma_z = c * z^2 (1/m) added to the covariance; 0 = depth taken as
  // exact (pure reprojection covariance). Stereo: StereoDepthStddevCoefficient().
  double depth_stddev_coefficient = 0;
  // Calibration of the covariance (docs/benchmarks.md, "Registration covariance"). The
  // refinement's sigma^2 (J^T J)^-1 takes the inliers' pixel errors as independent; those of
  // real and rendered keyframes are not (feature localisation across views, depth looked up
  // at the nearest pixel), and it was 5-15x over-confident. The covariance reported is
  //   pixel_variance_scale * max(sigma^2, min_pixel_stddev^2) * (J^T J)^-1 + depth term.
  // 6.5 makes the mean NEES 6 on simulated pairs with known truth (the `human` and `exo`
  // scenarios, seed 2). The floor matters only for nearly identical views, whose residuals
  // say 0.01 px. 1 and 0 give the uncalibrated covariance.
  // The degeneracy test (max_translation_stddev) reads the uncalibrated one, so the
  // calibration does not change which registrations are accepted.
  double pixel_variance_scale = 6.5;
  double min_pixel_stddev = 0.1;  // pixels

  // Returns true when the options are usable; otherwise fills *error.
  bool IsValid(std::string* error) const;
};

// Why a registration failed; kNone on success.
enum class RegistrationFailure {
  kNone,
  kInvalidInput,
  kTooFewMatches,
  kTooFewInliers,
  kDegenerate,
  kPnpFailed,
};

// Returns "none", "invalid_input", "too_few_matches", "too_few_inliers", "degenerate",
// "pnp_failed".
const char* RegistrationFailureName(RegistrationFailure failure);

// What happened inside one registration (counts and wall-clock milliseconds).
struct RegistrationDiagnostics {
  int query_keypoints = 0;
  int candidate_keypoints = 0;
  int matches = 0;             // after the ratio test (and cross check)
  int matches_with_depth = 0;  // of those, with a usable candidate depth
  int ransac_inliers = 0;
  int inliers = 0;                 // after refinement
  double rms_reprojection_px = 0;  // over the final inliers
  double inlier_area_fraction = 0;
  double point_spread_ratio = 0;
  double matching_ms = 0, pnp_ms = 0, refine_ms = 0;
};

// The outcome of Register(): on success `status` is ok and the pose fields are set.
struct RegistrationResult {
  Status status;  // FailedPrecondition with the reason when rejected; InvalidArgument on bad input
  RegistrationFailure failure = RegistrationFailure::kNone;
  Eigen::Isometry3d T_candidate_query = Eigen::Isometry3d::Identity();  // camera frames
  Eigen::Isometry3d T_base = Eigen::Isometry3d::Identity();             // T_bp_bq
  int inliers = 0;
  Matrix6d covariance_camera = Matrix6d::Zero();  // of T_candidate_query
  Matrix6d covariance_base = Matrix6d::Zero();    // of T_base, the edge's covariance
  RegistrationDiagnostics diagnostics;

  bool ok() const { return status.ok(); }
  // The registration as an inter-session edge candidate -> query with information = cov^-1.
  Edge ToEdge(int64_t candidate_vertex, int64_t query_vertex) const;
};

// Registers the query image against the candidate image with depth. `candidate_depth` is
// CV_32F metres (0 = unknown) aligned with the candidate's features. Never throws.
RegistrationResult Register(const ImageFeatures& query, const PinholeCamera& query_camera,
                            const ImageFeatures& candidate, const cv::Mat& candidate_depth,
                            const PinholeCamera& candidate_camera,
                            const RegistrationOptions& options = {});

// One candidate keyframe for SelectBestCandidate (pointers are not owned; must outlive call).
struct CandidateView {
  int64_t id = 0;  // e.g. the candidate's vertex id
  const ImageFeatures* features = nullptr;
  const cv::Mat* depth = nullptr;  // CV_32F metres
  PinholeCamera camera;
};

// The outcome of SelectBestCandidate: the best accepted candidate, and every attempt.
struct CandidateSelection {
  int best_index = -1;  // into `attempts`/the candidates; -1 when every candidate was rejected
  int64_t best_id = 0;
  std::vector<RegistrationResult> attempts;  // one per candidate, in input order

  bool found() const { return best_index >= 0; }
  const RegistrationResult& best() const { return attempts.at(best_index); }
};

// Registers the query against each candidate and picks the accepted one with most inliers
// (ties: the first); rejected candidates (below min_inliers, degenerate) never win.
CandidateSelection SelectBestCandidate(const ImageFeatures& query,
                                       const PinholeCamera& query_camera,
                                       const std::vector<CandidateView>& candidates,
                                       const RegistrationOptions& options = {});

}  // namespace exomap::core::registration
