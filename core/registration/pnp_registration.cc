#include "core/registration/pnp_registration.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/features2d.hpp>

#include "core/common/stopwatch.h"
#include "core/registration/pose_refinement.h"

namespace exomap::core::registration {
namespace {

// Query-candidate correspondences with the candidate point in 3D.
struct Correspondences {
  std::vector<Eigen::Vector3d> points;  // candidate camera frame
  std::vector<Eigen::Vector2d> pixels;  // query image
};

Status CheckFeatures(const ImageFeatures& f, const char* which) {
  if (f.descriptors.rows != static_cast<int>(f.keypoints.size())) {
    return InvalidArgument(std::string(which) + " features: descriptor rows != keypoints");
  }
  if (!f.keypoints.empty() && (f.descriptors.type() != CV_32F || f.descriptors.cols != 128)) {
    return InvalidArgument(std::string(which) + " features: descriptors must be N x 128 CV_32F");
  }
  return Status::Ok();
}

// Ratio-test matches query -> candidate, each candidate keypoint used at most once.
StatusOr<std::vector<cv::DMatch>> MatchFeatures(const ImageFeatures& query,
                                                const ImageFeatures& candidate,
                                                const RegistrationOptions& options) {
  std::vector<std::vector<cv::DMatch>> knn;
  std::vector<std::vector<cv::DMatch>> back;
  try {
    cv::BFMatcher matcher(cv::NORM_L2);
    matcher.knnMatch(query.descriptors, candidate.descriptors, knn, 2);
    if (options.cross_check) matcher.knnMatch(candidate.descriptors, query.descriptors, back, 1);
  } catch (const cv::Exception& e) {
    return Internal(std::string("descriptor matching failed in OpenCV: ") + e.what());
  }
  std::vector<int> best_for_train(candidate.size(), -1);
  std::vector<cv::DMatch> kept;
  for (const auto& m : knn) {
    if (m.size() < 2 || !(m[0].distance < options.ratio * m[1].distance)) continue;
    if (options.cross_check &&
        (back[m[0].trainIdx].empty() || back[m[0].trainIdx][0].trainIdx != m[0].queryIdx)) {
      continue;
    }
    int& slot = best_for_train[m[0].trainIdx];
    if (slot < 0) {
      slot = static_cast<int>(kept.size());
      kept.push_back(m[0]);
    } else if (m[0].distance < kept[slot].distance) {
      kept[slot] = m[0];
    }
  }
  return kept;
}

// The candidate depth at pixel (u, v) when its 3x3 neighbourhood is smooth; 0 otherwise.
double SmoothDepthAt(const cv::Mat& depth, double u, double v, const RegistrationOptions& o) {
  const int c = static_cast<int>(std::lround(u)), r = static_cast<int>(std::lround(v));
  if (r < 1 || c < 1 || r >= depth.rows - 1 || c >= depth.cols - 1) return 0;
  const double z = depth.at<float>(r, c);
  if (!(z >= o.min_depth && z <= o.max_depth)) return 0;
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) {
      const double zn = depth.at<float>(r + dr, c + dc);
      if (!(zn > 0) || std::abs(zn - z) > o.max_depth_step * z) return 0;
    }
  }
  return z;
}

Correspondences Lift(const std::vector<cv::DMatch>& matches, const ImageFeatures& query,
                     const ImageFeatures& candidate, const cv::Mat& depth,
                     const PinholeCamera& candidate_camera, const RegistrationOptions& options) {
  Correspondences c;
  for (const cv::DMatch& m : matches) {
    const cv::Point2f& pc = candidate.keypoints[m.trainIdx].pt;
    const double z = SmoothDepthAt(depth, pc.x, pc.y, options);
    if (z <= 0) continue;
    c.points.push_back(candidate_camera.BackProject(pc.x, pc.y, z));
    const cv::Point2f& pq = query.keypoints[m.queryIdx].pt;
    c.pixels.emplace_back(pq.x, pq.y);
  }
  return c;
}

// Indices of correspondences that reproject within the threshold under T_candidate_query.
std::vector<int> InliersOf(const Correspondences& c, const PinholeCamera& cam,
                           const Eigen::Isometry3d& T, double threshold_px) {
  std::vector<int> inliers;
  const Eigen::Isometry3d T_qc = T.inverse();
  for (size_t i = 0; i < c.points.size(); ++i) {
    const Eigen::Vector3d y = T_qc * c.points[i];
    if (y.z() > 1e-6 && (cam.Project(y) - c.pixels[i]).norm() < threshold_px) {
      inliers.push_back(static_cast<int>(i));
    }
  }
  return inliers;
}

Correspondences Subset(const Correspondences& c, const std::vector<int>& idx) {
  Correspondences s;
  for (int i : idx) {
    s.points.push_back(c.points[i]);
    s.pixels.push_back(c.pixels[i]);
  }
  return s;
}

// PnP-RANSAC: the initial T_candidate_query and its inlier indices.
Status RunRansac(const Correspondences& c, const PinholeCamera& cam,
                 const RegistrationOptions& options, Eigen::Isometry3d* T,
                 std::vector<int>* inliers) {
  std::vector<cv::Point3d> obj;
  std::vector<cv::Point2d> img;
  for (size_t i = 0; i < c.points.size(); ++i) {
    obj.emplace_back(c.points[i].x(), c.points[i].y(), c.points[i].z());
    img.emplace_back(c.pixels[i].x(), c.pixels[i].y());
  }
  const cv::Matx33d K(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  bool ok = false;
  try {
    ok =
        cv::solvePnPRansac(obj, img, K, cv::noArray(), rvec, tvec, false, options.ransac_iterations,
                           static_cast<float>(options.ransac_threshold_px),
                           options.ransac_confidence, *inliers, cv::SOLVEPNP_AP3P);
  } catch (const cv::Exception& e) {
    return Internal(std::string("solvePnPRansac failed in OpenCV: ") + e.what());
  }
  if (!ok || rvec.empty() || tvec.empty()) return FailedPrecondition("PnP-RANSAC found no pose");
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  cv::cv2eigen(R, r);
  cv::cv2eigen(tvec, t);
  Eigen::Isometry3d T_qc = Eigen::Isometry3d::Identity();
  T_qc.linear() = r;
  T_qc.translation() = t;
  *T = T_qc.inverse();
  return Status::Ok();
}

RegistrationResult Fail(RegistrationResult r, RegistrationFailure failure, std::string why) {
  r.failure = failure;
  r.status = failure == RegistrationFailure::kInvalidInput ? InvalidArgument(std::move(why))
                                                           : FailedPrecondition(std::move(why));
  return r;
}

// Fraction of the query image covered by the inliers' bounding box.
double AreaFraction(const Correspondences& c, const PinholeCamera& cam, const ImageFeatures& q) {
  if (c.pixels.empty()) return 0;
  Eigen::Vector2d lo = c.pixels[0], hi = c.pixels[0];
  for (const auto& p : c.pixels) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double w = q.image_width > 0 ? q.image_width : cam.width;
  const double h = q.image_height > 0 ? q.image_height : cam.height;
  if (w <= 0 || h <= 0) return 1.0;  // unknown image size: no area test
  return (hi - lo).prod() / (w * h);
}

// The calibrated covariance of a refinement (RegistrationOptions::pixel_variance_scale):
// the pixel part with its noise floored and scaled, plus the depth part unchanged.
Matrix6d CalibratedCovariance(const PoseRefinement& refined, const RegistrationOptions& options) {
  const double floor2 = options.min_pixel_stddev * options.min_pixel_stddev;
  const double sigma2 = options.pixel_variance_scale * std::max(refined.sigma2_px, floor2);
  return sigma2 * refined.unit_pixel_covariance + refined.depth_covariance;
}

// sqrt(second / largest eigenvalue) of the 3D points' scatter: ~0 when nearly collinear.
double SpreadRatio(const Correspondences& c) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : c.points) mean += p;
  mean /= std::max<size_t>(1, c.points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : c.points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues();
  return ev(2) > 0 ? std::sqrt(std::max(0.0, ev(1)) / ev(2)) : 0;
}

}  // namespace

bool RegistrationOptions::IsValid(std::string* error) const {
  if (!(ratio > 0 && ratio <= 1)) {
    *error = "ratio must be in (0, 1]";
  } else if (min_matches < 6 || min_inliers < 6) {
    *error = "min_matches and min_inliers must be >= 6";
  } else if (!(ransac_threshold_px > 0) || ransac_iterations < 1 ||
             !(ransac_confidence > 0 && ransac_confidence < 1)) {
    *error = "need ransac_threshold_px > 0, ransac_iterations >= 1, 0 < confidence < 1";
  } else if (!(min_depth > 0) || !(max_depth > min_depth) || !(max_depth_step > 0)) {
    *error = "need 0 < min_depth < max_depth and max_depth_step > 0";
  } else if (refine_iterations < 1 || !(max_translation_stddev > 0) ||
             !(depth_stddev_coefficient >= 0)) {
    *error = "need refine_iterations >= 1, max_translation_stddev > 0, depth coefficient >= 0";
  } else if (!(pixel_variance_scale > 0) || !std::isfinite(pixel_variance_scale) ||
             !(min_pixel_stddev >= 0) || !std::isfinite(min_pixel_stddev)) {
    *error = "need a finite pixel_variance_scale > 0 and a finite min_pixel_stddev >= 0";
  } else {
    return true;
  }
  return false;
}

const char* RegistrationFailureName(RegistrationFailure failure) {
  switch (failure) {
    case RegistrationFailure::kNone:
      return "none";
    case RegistrationFailure::kInvalidInput:
      return "invalid_input";
    case RegistrationFailure::kTooFewMatches:
      return "too_few_matches";
    case RegistrationFailure::kTooFewInliers:
      return "too_few_inliers";
    case RegistrationFailure::kDegenerate:
      return "degenerate";
    case RegistrationFailure::kPnpFailed:
      return "pnp_failed";
  }
  return "unknown";
}

Edge RegistrationResult::ToEdge(int64_t candidate_vertex, int64_t query_vertex) const {
  Edge e;
  e.from = candidate_vertex;
  e.to = query_vertex;
  e.T_from_to = Pose::FromIsometry(T_base);
  e.kind = EdgeKind::kInterSession;
  Matrix6d info = covariance_base.inverse();
  e.information = 0.5 * (info + info.transpose());
  return e;
}

RegistrationResult Register(const ImageFeatures& query, const PinholeCamera& query_camera,
                            const ImageFeatures& candidate, const cv::Mat& candidate_depth,
                            const PinholeCamera& candidate_camera,
                            const RegistrationOptions& options) {
  RegistrationResult r;
  RegistrationDiagnostics& d = r.diagnostics;
  d.query_keypoints = static_cast<int>(query.size());
  d.candidate_keypoints = static_cast<int>(candidate.size());
  std::string error;
  if (!options.IsValid(&error))
    return Fail(r, RegistrationFailure::kInvalidInput, "options: " + error);
  if (!query_camera.IsValid() || !candidate_camera.IsValid()) {
    return Fail(r, RegistrationFailure::kInvalidInput, "camera intrinsics must be positive");
  }
  for (Status s : {CheckFeatures(query, "query"), CheckFeatures(candidate, "candidate")}) {
    if (!s.ok()) return Fail(r, RegistrationFailure::kInvalidInput, s.message());
  }
  if (candidate_depth.empty() || candidate_depth.type() != CV_32FC1) {
    return Fail(r, RegistrationFailure::kInvalidInput,
                "candidate depth must be a non-empty CV_32F image in metres");
  }
  if (std::min(query.size(), candidate.size()) < static_cast<size_t>(options.min_matches)) {
    return Fail(r, RegistrationFailure::kTooFewMatches,
                "too few keypoints (" + std::to_string(d.query_keypoints) + " query, " +
                    std::to_string(d.candidate_keypoints) + " candidate)");
  }
  Stopwatch watch;
  StatusOr<std::vector<cv::DMatch>> matches = MatchFeatures(query, candidate, options);
  if (!matches.ok()) return Fail(r, RegistrationFailure::kPnpFailed, matches.status().message());
  d.matches = static_cast<int>(matches->size());
  const Correspondences all =
      Lift(*matches, query, candidate, candidate_depth, candidate_camera, options);
  d.matches_with_depth = static_cast<int>(all.points.size());
  d.matching_ms = watch.Milliseconds();
  if (d.matches_with_depth < options.min_matches) {
    return Fail(r, RegistrationFailure::kTooFewMatches,
                "too few matches with depth: " + std::to_string(d.matches_with_depth) + " of " +
                    std::to_string(d.matches) + " (need " + std::to_string(options.min_matches) +
                    ")");
  }
  watch.Restart();
  Eigen::Isometry3d T;
  std::vector<int> inliers;
  Status s = RunRansac(all, query_camera, options, &T, &inliers);
  d.pnp_ms = watch.Milliseconds();
  d.ransac_inliers = static_cast<int>(inliers.size());
  if (!s.ok()) return Fail(r, RegistrationFailure::kPnpFailed, s.message());
  if (d.ransac_inliers < options.min_inliers) {
    return Fail(r, RegistrationFailure::kTooFewInliers,
                "too few PnP-RANSAC inliers: " + std::to_string(d.ransac_inliers) + " (need " +
                    std::to_string(options.min_inliers) + ")");
  }
  watch.Restart();
  // Two rounds: refine on the RANSAC inliers, re-select inliers at the refined pose, refine.
  StatusOr<PoseRefinement> refined = FailedPrecondition("not run");
  Correspondences in;
  for (int round = 0; round < 2; ++round) {
    in = Subset(all, inliers);
    std::vector<double> depth_sd;
    if (options.depth_stddev_coefficient > 0) {
      for (const auto& p : in.points)
        depth_sd.push_back(options.depth_stddev_coefficient * p.z() * p.z());
    }
    refined =
        RefinePose(in.points, in.pixels, query_camera, T, options.refine_iterations, depth_sd);
    if (!refined.ok()) break;
    T = refined->T_candidate_query;
    if (round == 1) break;
    std::vector<int> next = InliersOf(all, query_camera, T, options.ransac_threshold_px);
    if (next == inliers || static_cast<int>(next.size()) < options.min_inliers) break;
    inliers = std::move(next);
  }
  d.refine_ms = watch.Milliseconds();
  if (!refined.ok()) return Fail(r, RegistrationFailure::kDegenerate, refined.status().message());
  d.inliers = static_cast<int>(in.points.size());
  d.rms_reprojection_px = refined->rms_px;
  if (d.inliers < options.min_inliers) {
    return Fail(r, RegistrationFailure::kTooFewInliers,
                "too few inliers after refinement: " + std::to_string(d.inliers) + " (need " +
                    std::to_string(options.min_inliers) + ")");
  }
  // The refinement keeps its first round when re-selecting inliers finds too few; that
  // round can start from a bad PnP pose and settle with most of its "inliers" tens of
  // pixels off (accepted 1-2 m / 20-40 degrees wrong on simulated pairs). Count them again.
  const int fitting = static_cast<int>(
      InliersOf(in, query_camera, T, options.ransac_threshold_px).size());
  if (fitting < options.min_inliers) {
    return Fail(r, RegistrationFailure::kTooFewInliers,
                "the refined pose fits only " + std::to_string(fitting) + " of its " +
                    std::to_string(d.inliers) + " inliers (need " +
                    std::to_string(options.min_inliers) + ")");
  }
  r.inliers = d.inliers;
  r.T_candidate_query = T;
  r.covariance_camera = CalibratedCovariance(*refined, options);
  r.T_base = candidate_camera.T_base_camera * T * query_camera.T_base_camera.inverse();
  const Matrix6d ad = RightPerturbationAdjoint(query_camera.T_base_camera);
  r.covariance_base = ad * r.covariance_camera * ad.transpose();
  r.covariance_base = 0.5 * (r.covariance_base + r.covariance_base.transpose()).eval();

  d.inlier_area_fraction = AreaFraction(in, query_camera, query);
  d.point_spread_ratio = SpreadRatio(in);
  const double max_sd = std::sqrt(
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(refined->covariance.topLeftCorner<3, 3>())
          .eigenvalues()(2));
  if (d.inlier_area_fraction < options.min_inlier_area_fraction) {
    return Fail(
        r, RegistrationFailure::kDegenerate,
        "inliers cover only " + std::to_string(d.inlier_area_fraction) + " of the query image");
  }
  if (d.point_spread_ratio < options.min_point_spread_ratio) {
    return Fail(r, RegistrationFailure::kDegenerate, "inlier 3D points are nearly collinear");
  }
  if (!(max_sd <= options.max_translation_stddev)) {
    return Fail(r, RegistrationFailure::kDegenerate,
                "translation is poorly constrained (stddev " + std::to_string(max_sd) + " m)");
  }
  r.status = Status::Ok();
  return r;
}

CandidateSelection SelectBestCandidate(const ImageFeatures& query,
                                       const PinholeCamera& query_camera,
                                       const std::vector<CandidateView>& candidates,
                                       const RegistrationOptions& options) {
  CandidateSelection out;
  out.attempts.reserve(candidates.size());
  for (size_t i = 0; i < candidates.size(); ++i) {
    const CandidateView& c = candidates[i];
    if (c.features == nullptr || c.depth == nullptr) {
      RegistrationResult bad;
      out.attempts.push_back(Fail(bad, RegistrationFailure::kInvalidInput,
                                  "candidate " + std::to_string(c.id) + " has no features/depth"));
      continue;
    }
    out.attempts.push_back(Register(query, query_camera, *c.features, *c.depth, c.camera, options));
    const RegistrationResult& a = out.attempts.back();
    if (a.ok() && (out.best_index < 0 || a.inliers > out.best().inliers)) {
      out.best_index = static_cast<int>(i);
      out.best_id = c.id;
    }
  }
  return out;
}

}  // namespace exomap::core::registration
