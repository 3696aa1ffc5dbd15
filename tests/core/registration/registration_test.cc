// Registration on synthetic scenes with exactly known geometry (always runs, no data needed).

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "core/registration/features.h"
#include "core/registration/pnp_registration.h"
#include "core/registration/pose_refinement.h"
#include "tests/core/registration/synthetic_scene.h"

namespace exomap::core::registration {
namespace {

using testing::MakePose;
using testing::PoseError;

// A tilted textured plane ~2.5 m ahead of the candidate camera, and its depth and features.
struct Scene {
  testing::TexturedPlane plane;
  PinholeCamera cam = testing::TestCamera();
  cv::Mat depth;
  ImageFeatures features;
};

Scene MakeScene(uint64_t seed) {
  Scene s;
  s.plane = testing::TiltedPlane(seed);
  s.depth = testing::RenderDepth(s.plane, s.cam);
  auto f = ExtractSift(testing::Render(s.plane, s.cam, Eigen::Isometry3d::Identity()));
  EXPECT_TRUE(f.ok()) << f.status().ToString();
  s.features = f.ok() ? *f : ImageFeatures{};
  return s;
}

ImageFeatures ViewFeatures(const Scene& s, const Eigen::Isometry3d& T_candidate_query,
                           const SiftOptions& options = {}) {
  auto f = ExtractSift(testing::Render(s.plane, s.cam, T_candidate_query), options);
  EXPECT_TRUE(f.ok()) << f.status().ToString();
  return f.ok() ? *f : ImageFeatures{};
}

bool IsSymmetricPositiveDefinite(const Matrix6d& m) {
  if (!m.allFinite() || !(m - m.transpose()).isZero(1e-12 * m.norm())) return false;
  return Eigen::SelfAdjointEigenSolver<Matrix6d>(m).eigenvalues()(0) > 0;
}

TEST(RegistrationTest, RecoversKnownPoseOfTexturedPlane) {
  const Scene scene = MakeScene(1);
  const Eigen::Isometry3d truth = MakePose({0.30, -0.10, 0.20}, {0.2, 1.0, 0.1}, 8.0);
  const ImageFeatures query = ViewFeatures(scene, truth);
  const RegistrationResult r = Register(query, scene.cam, scene.features, scene.depth, scene.cam);
  ASSERT_TRUE(r.ok()) << r.status.ToString();
  const auto [dt, dr] = PoseError(truth, r.T_candidate_query);
  std::printf("synthetic plane: %d inliers of %d matches, error %.2f mm / %.3f deg\n", r.inliers,
              r.diagnostics.matches, dt * 1000, dr);
  EXPECT_LT(dt, 0.01);
  EXPECT_LT(dr, 0.5);
  EXPECT_GE(r.inliers, 30);
  EXPECT_TRUE(IsSymmetricPositiveDefinite(r.covariance_camera));
  EXPECT_TRUE(IsSymmetricPositiveDefinite(r.covariance_base));
}

// A query extracted without SIFT's doubled first octave (as Localize does) is matched
// against the map's full-scale features: its keypoints must be in full-image pixels.
TEST(RegistrationTest, QueryWithoutUpsampledOctaveRecoversKnownPose) {
  const Scene scene = MakeScene(1);
  const Eigen::Isometry3d truth = MakePose({0.30, -0.10, 0.20}, {0.2, 1.0, 0.1}, 8.0);
  SiftOptions query_options;
  query_options.upsample_first_octave = false;
  const ImageFeatures query = ViewFeatures(scene, truth, query_options);
  const ImageFeatures full = ViewFeatures(scene, truth);
  EXPECT_EQ(query.image_width, full.image_width);
  EXPECT_LT(query.size(), full.size());
  const RegistrationResult r = Register(query, scene.cam, scene.features, scene.depth, scene.cam);
  ASSERT_TRUE(r.ok()) << r.status.ToString();
  const auto [dt, dr] = PoseError(truth, r.T_candidate_query);
  std::printf("query without the doubled octave: %zu of %zu keypoints, %d inliers, error "
              "%.2f mm / %.3f deg\n",
              query.size(), full.size(), r.inliers, dt * 1000, dr);
  EXPECT_LT(dt, 0.01);
  EXPECT_LT(dr, 0.5);
  EXPECT_LT(r.diagnostics.rms_reprojection_px, 1.0);
}

TEST(RegistrationTest, BaseFramePoseUsesCameraMountings) {
  Scene scene = MakeScene(2);
  const Eigen::Isometry3d truth = MakePose({-0.20, 0.05, 0.15}, {1.0, 0.3, 0.0}, 6.0);
  const ImageFeatures query = ViewFeatures(scene, truth);
  PinholeCamera cand_cam = scene.cam, query_cam = scene.cam;
  cand_cam.T_base_camera = MakePose({0.1, 0.0, 0.5}, {0, 0, 1}, 90);
  query_cam.T_base_camera = MakePose({-0.05, 0.2, 0.4}, {1, 0, 0}, -15);
  const RegistrationResult r = Register(query, query_cam, scene.features, scene.depth, cand_cam);
  ASSERT_TRUE(r.ok()) << r.status.ToString();
  const Eigen::Isometry3d expected =
      cand_cam.T_base_camera * truth * query_cam.T_base_camera.inverse();
  const auto [dt, dr] = PoseError(expected, r.T_base);
  EXPECT_LT(dt, 0.01);
  EXPECT_LT(dr, 0.5);
  // The edge carries the same pose and the inverse covariance as information.
  const Edge e = r.ToEdge(7, 42);
  EXPECT_EQ(e.from, 7);
  EXPECT_EQ(e.to, 42);
  EXPECT_EQ(e.kind, EdgeKind::kInterSession);
  EXPECT_TRUE((e.information * r.covariance_base).isIdentity(1e-6));
  EXPECT_LT(PoseError(e.T_from_to.ToIsometry(), r.T_base).first, 1e-9);
}

TEST(RegistrationTest, RejectsUnrelatedImages) {
  const Scene a = MakeScene(3);
  const Scene b = MakeScene(4);
  const RegistrationResult r = Register(b.features, b.cam, a.features, a.depth, a.cam);
  std::printf("unrelated pair: %d matches, %d with depth, %d RANSAC inliers -> %s\n",
              r.diagnostics.matches, r.diagnostics.matches_with_depth, r.diagnostics.ransac_inliers,
              RegistrationFailureName(r.failure));
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(r.failure == RegistrationFailure::kTooFewMatches ||
              r.failure == RegistrationFailure::kTooFewInliers)
      << RegistrationFailureName(r.failure) << ": " << r.status.ToString();
  EXPECT_EQ(r.status.code(), StatusCode::kFailedPrecondition);
  // With the match gate opened, RANSAC runs and the inlier gate rejects the pair.
  RegistrationOptions options;
  options.min_matches = 6;
  const RegistrationResult ransac =
      Register(b.features, b.cam, a.features, a.depth, a.cam, options);
  EXPECT_EQ(ransac.failure, RegistrationFailure::kTooFewInliers) << ransac.status.ToString();
  EXPECT_LT(ransac.diagnostics.ransac_inliers, options.min_inliers);
}

TEST(RegistrationTest, RejectsInliersCrowdedInASmallPatch) {
  Scene scene = MakeScene(5);
  // Keep only the candidate depth of a 160 x 120 patch: every inlier lies inside it.
  cv::Mat patch = cv::Mat::zeros(scene.depth.size(), CV_32F);
  scene.depth(cv::Rect(300, 180, 160, 120)).copyTo(patch(cv::Rect(300, 180, 160, 120)));
  const ImageFeatures query = ViewFeatures(scene, MakePose({0.05, 0, 0}, {0, 1, 0}, 1.0));
  RegistrationOptions options;
  options.min_inlier_area_fraction = 0.1;  // the patch covers ~5 % of the image
  const RegistrationResult r =
      Register(query, scene.cam, scene.features, patch, scene.cam, options);
  EXPECT_EQ(r.failure, RegistrationFailure::kDegenerate) << r.status.ToString();
  EXPECT_GE(r.diagnostics.inliers, 30) << "the patch must hold enough inliers for this test";
  EXPECT_FALSE(r.ok());
  options.min_inlier_area_fraction = 0.01;
  EXPECT_TRUE(Register(query, scene.cam, scene.features, patch, scene.cam, options).ok());
}

TEST(RegistrationTest, RejectsNearlyCollinearPoints) {
  Scene scene = MakeScene(10);
  SiftOptions all;
  all.max_features = 0;
  scene.features =
      *ExtractSift(testing::Render(scene.plane, scene.cam, Eigen::Isometry3d::Identity()), all);
  // Depth only along a 16-pixel strip across the image: the 3D inliers lie nearly on a line.
  cv::Mat strip = cv::Mat::zeros(scene.depth.size(), CV_32F);
  const cv::Rect band(20, 232, 712, 16);
  scene.depth(band).copyTo(strip(band));
  const ImageFeatures query = ViewFeatures(scene, MakePose({0.05, 0, 0}, {0, 1, 0}, 1.0), all);
  RegistrationOptions options;
  options.min_inlier_area_fraction = 0;
  options.min_point_spread_ratio = 0.05;
  const RegistrationResult r =
      Register(query, scene.cam, scene.features, strip, scene.cam, options);
  EXPECT_EQ(r.failure, RegistrationFailure::kDegenerate) << r.status.ToString();
  EXPECT_GE(r.diagnostics.inliers, 30) << "the strip must hold enough inliers for this test";
  EXPECT_LT(r.diagnostics.point_spread_ratio, 0.05);
}

TEST(RegistrationTest, CrossCheckKeepsOnlyMutualMatches) {
  const Scene scene = MakeScene(9);
  const Eigen::Isometry3d truth = MakePose({0.1, 0.1, 0.1}, {1, 1, 0}, 5.0);
  const ImageFeatures query = ViewFeatures(scene, truth);
  RegistrationOptions options;
  options.ratio = 0.95;  // loose, so that the cross check has something to remove
  const RegistrationResult plain =
      Register(query, scene.cam, scene.features, scene.depth, scene.cam, options);
  options.cross_check = true;
  const RegistrationResult mutual =
      Register(query, scene.cam, scene.features, scene.depth, scene.cam, options);
  ASSERT_TRUE(plain.ok() && mutual.ok()) << plain.status.ToString() << mutual.status.ToString();
  EXPECT_LT(mutual.diagnostics.matches, plain.diagnostics.matches);
  EXPECT_LT(PoseError(truth, mutual.T_candidate_query).first, 0.01);
}

TEST(RegistrationTest, InvalidInputIsReportedNotThrown) {
  const Scene scene = MakeScene(6);
  const RegistrationResult no_depth =
      Register(scene.features, scene.cam, scene.features, cv::Mat(), scene.cam);
  EXPECT_EQ(no_depth.failure, RegistrationFailure::kInvalidInput);
  EXPECT_EQ(no_depth.status.code(), StatusCode::kInvalidArgument);
  cv::Mat depth16(scene.depth.size(), CV_16U, cv::Scalar(1000));
  EXPECT_EQ(Register(scene.features, scene.cam, scene.features, depth16, scene.cam).failure,
            RegistrationFailure::kInvalidInput);
  PinholeCamera bad = scene.cam;
  bad.fx = 0;
  EXPECT_EQ(Register(scene.features, bad, scene.features, scene.depth, scene.cam).failure,
            RegistrationFailure::kInvalidInput);
  RegistrationOptions options;
  options.ratio = 1.5;
  EXPECT_EQ(
      Register(scene.features, scene.cam, scene.features, scene.depth, scene.cam, options).failure,
      RegistrationFailure::kInvalidInput);
}

TEST(RegistrationTest, SelectsTheCandidateWithMostInliers) {
  const Scene right = MakeScene(7);
  const Scene wrong = MakeScene(8);
  const Eigen::Isometry3d truth = MakePose({0.1, 0.05, -0.1}, {0, 1, 0}, 4.0);
  const ImageFeatures query = ViewFeatures(right, truth);
  // A weaker view of the right scene: fewer features, so fewer inliers.
  SiftOptions few;
  few.max_features = 150;
  auto weak =
      ExtractSift(testing::Render(right.plane, right.cam, Eigen::Isometry3d::Identity()), few);
  ASSERT_TRUE(weak.ok());
  const std::vector<CandidateView> candidates = {
      {11, &wrong.features, &wrong.depth, wrong.cam},
      {12, &*weak, &right.depth, right.cam},
      {13, &right.features, &right.depth, right.cam},
  };
  const CandidateSelection sel = SelectBestCandidate(query, right.cam, candidates);
  ASSERT_TRUE(sel.found());
  ASSERT_EQ(sel.attempts.size(), 3u);
  EXPECT_FALSE(sel.attempts[0].ok());
  EXPECT_EQ(sel.best_id, 13);
  EXPECT_EQ(sel.best_index, 2);
  EXPECT_GT(sel.attempts[2].inliers, sel.attempts[1].inliers);
  EXPECT_LT(PoseError(truth, sel.best().T_candidate_query).first, 0.01);

  const CandidateSelection none =
      SelectBestCandidate(query, right.cam, {{11, &wrong.features, &wrong.depth, wrong.cam}});
  EXPECT_FALSE(none.found());
}

// Noisy projections of random points for the covariance tests.
void MakeCorrespondences(int n, double noise_px, std::mt19937* rng, const PinholeCamera& cam,
                         const Eigen::Isometry3d& T_cq, std::vector<Eigen::Vector3d>* points,
                         std::vector<Eigen::Vector2d>* pixels) {
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, noise_px);
  points->clear();
  pixels->clear();
  while (static_cast<int>(points->size()) < n) {
    const Eigen::Vector3d p =
        cam.BackProject(u(*rng) * cam.width, u(*rng) * cam.height, 1.5 + 3.0 * u(*rng));
    const Eigen::Vector3d y = T_cq.inverse() * p;
    if (y.z() < 0.5) continue;
    const Eigen::Vector2d px = cam.Project(y);
    points->push_back(p);
    pixels->push_back(px + Eigen::Vector2d(g(*rng), g(*rng)));
  }
}

TEST(PoseRefinementTest, CovarianceShrinksWithMoreInliers) {
  const PinholeCamera cam = testing::TestCamera();
  const Eigen::Isometry3d T = MakePose({0.2, 0.0, 0.1}, {0, 1, 0}, 5.0);
  std::mt19937 rng(3);
  std::vector<Eigen::Vector3d> pts;
  std::vector<Eigen::Vector2d> px;
  MakeCorrespondences(40, 0.7, &rng, cam, T, &pts, &px);
  auto few = RefinePose(pts, px, cam, T);
  MakeCorrespondences(400, 0.7, &rng, cam, T, &pts, &px);
  auto many = RefinePose(pts, px, cam, T);
  ASSERT_TRUE(few.ok() && many.ok());
  EXPECT_TRUE(IsSymmetricPositiveDefinite(few->covariance));
  EXPECT_TRUE(IsSymmetricPositiveDefinite(many->covariance));
  // Ten times the points: about a tenth of the variance in every direction.
  for (int i = 0; i < 6; ++i) EXPECT_LT(many->covariance(i, i), 0.3 * few->covariance(i, i));
}

TEST(PoseRefinementTest, CovarianceMatchesTheSpreadOfEstimates) {
  const PinholeCamera cam = testing::TestCamera();
  const Eigen::Isometry3d T = MakePose({0.3, -0.1, 0.2}, {0.3, 1, 0}, 7.0);
  std::mt19937 rng(5);
  std::vector<Eigen::Vector3d> pts;
  std::vector<Eigen::Vector2d> px;
  MakeCorrespondences(60, 1.0, &rng, cam, T, &pts, &px);
  const std::vector<Eigen::Vector3d> fixed_points = pts;
  std::vector<Eigen::Vector2d> clean(px.size());
  for (size_t i = 0; i < pts.size(); ++i) clean[i] = cam.Project(T.inverse() * pts[i]);
  // Monte Carlo: the spread of the right-perturbation error over repeated noise draws.
  const int kTrials = 300;
  std::normal_distribution<double> g(0, 1.0);
  Matrix6d empirical = Matrix6d::Zero(), predicted = Matrix6d::Zero();
  for (int k = 0; k < kTrials; ++k) {
    for (size_t i = 0; i < clean.size(); ++i) px[i] = clean[i] + Eigen::Vector2d(g(rng), g(rng));
    auto r = RefinePose(fixed_points, px, cam, T, 20);
    ASSERT_TRUE(r.ok());
    const Eigen::Isometry3d e = T.inverse() * r->T_candidate_query;
    Eigen::Matrix<double, 6, 1> delta;
    const Eigen::AngleAxisd aa(e.rotation());
    delta << e.translation(), aa.axis() * aa.angle();
    empirical += delta * delta.transpose() / kTrials;
    predicted += r->covariance / kTrials;
  }
  for (int i = 0; i < 6; ++i) {
    const double ratio = empirical(i, i) / predicted(i, i);
    EXPECT_GT(ratio, 0.7) << "component " << i;
    EXPECT_LT(ratio, 1.4) << "component " << i;
  }
}

TEST(PoseRefinementTest, DepthNoiseTermMatchesTheSpreadOfEstimates) {
  const PinholeCamera cam = testing::TestCamera();
  const Eigen::Isometry3d T = MakePose({0.3, -0.1, 0.2}, {0.3, 1, 0}, 7.0);
  std::mt19937 rng(8);
  std::vector<Eigen::Vector3d> pts;
  std::vector<Eigen::Vector2d> px;
  MakeCorrespondences(80, 0.0, &rng, cam, T, &pts, &px);
  const double kCoefficient = 0.01;  // sigma_z = 9 cm at 3 m
  std::vector<double> sd;
  for (const auto& p : pts) sd.push_back(kCoefficient * p.z() * p.z());
  const int kTrials = 300;
  std::normal_distribution<double> g(0, 1.0);
  Matrix6d empirical = Matrix6d::Zero(), predicted = Matrix6d::Zero(),
           pixel_only = Matrix6d::Zero();
  std::vector<Eigen::Vector3d> noisy(pts.size());
  std::vector<Eigen::Vector2d> noisy_px(px.size());
  for (int k = 0; k < kTrials; ++k) {
    for (size_t i = 0; i < pts.size(); ++i) {
      noisy[i] = pts[i] * (1.0 + sd[i] * g(rng) / pts[i].z());
      noisy_px[i] = px[i] + 0.2 * Eigen::Vector2d(g(rng), g(rng));
    }
    auto r = RefinePose(noisy, noisy_px, cam, T, 20, sd);
    auto r0 = RefinePose(noisy, noisy_px, cam, T, 20);
    ASSERT_TRUE(r.ok() && r0.ok());
    const Eigen::Isometry3d e = T.inverse() * r->T_candidate_query;
    Eigen::Matrix<double, 6, 1> delta;
    const Eigen::AngleAxisd aa(e.rotation());
    delta << e.translation(), aa.axis() * aa.angle();
    empirical += delta * delta.transpose() / kTrials;
    predicted += r->covariance / kTrials;
    pixel_only += r0->covariance / kTrials;
  }
  // Pixel-only covariance is too small somewhere; with the depth term it is never too small
  // by more than sampling noise and at most ~3x too large (the conservative side).
  double worst_pixel_only = 0;
  for (int i = 0; i < 6; ++i) {
    const double ratio = empirical(i, i) / predicted(i, i);
    worst_pixel_only = std::max(worst_pixel_only, empirical(i, i) / pixel_only(i, i));
    std::printf("component %d: empirical / predicted %.2f, / pixel-only %.2f\n", i, ratio,
                empirical(i, i) / pixel_only(i, i));
    EXPECT_GT(ratio, 0.3) << "component " << i;
    EXPECT_LT(ratio, 1.25) << "component " << i;
  }
  EXPECT_GT(worst_pixel_only, 2.0);
}

TEST(PoseRefinementTest, AdjointMovesPerturbationIntoBaseFrame) {
  const Eigen::Isometry3d T = MakePose({0.3, -0.1, 0.2}, {0.3, 1, 0}, 7.0);
  const Eigen::Isometry3d A = MakePose({0.1, 0.2, 0.3}, {1, 0, 0}, 30);
  const Eigen::Isometry3d B = MakePose({-0.2, 0.1, 0.5}, {0, 1, 1}, -50);
  Eigen::Matrix<double, 6, 1> delta;
  delta << 1e-4, -2e-4, 3e-4, 2e-4, 1e-4, -3e-4;
  Eigen::Isometry3d E = Eigen::Isometry3d::Identity();
  E.linear() = Eigen::AngleAxisd(delta.tail<3>().norm(), delta.tail<3>().normalized()).matrix();
  E.translation() = delta.head<3>();
  const Eigen::Isometry3d base = A * T * B.inverse();
  const Eigen::Isometry3d e = base.inverse() * (A * T * E * B.inverse());
  const Eigen::AngleAxisd aa(e.rotation());
  Eigen::Matrix<double, 6, 1> got;
  got << e.translation(), aa.axis() * aa.angle();
  EXPECT_LT((got - RightPerturbationAdjoint(B) * delta).norm(), 1e-7);
}

}  // namespace
}  // namespace exomap::core::registration
