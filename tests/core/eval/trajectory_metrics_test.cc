#include "core/eval/trajectory_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>

#include "tests/missing_data.h"

namespace exomap::core {
namespace {

// A smooth 3D walk-like loop at `rate` Hz, heading along the velocity.
std::vector<StampedPose> MakeGroundTruth(int count, double rate, double t0 = 100.0,
                                         Eigen::Vector3d offset = Eigen::Vector3d::Zero()) {
  std::vector<StampedPose> traj(count);
  for (int i = 0; i < count; ++i) {
    const double s = i / rate;
    traj[i].t = t0 + s;
    traj[i].pose.translation =
        offset +
        Eigen::Vector3d(3 * std::cos(0.3 * s), 2 * std::sin(0.5 * s), 1 + 0.5 * std::sin(0.2 * s));
    const double yaw = std::atan2(std::cos(0.5 * s), -0.9 * std::sin(0.3 * s));
    traj[i].pose.rotation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(0.1 * std::sin(s), Eigen::Vector3d::UnitX());
  }
  return traj;
}

Eigen::Isometry3d SomeTransform() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).matrix();
  t.translation() = Eigen::Vector3d(4.0, -2.5, 0.7);
  return t;
}

// Expresses every pose of `traj` in another frame: p' = s R^T (p - t) for T = (R, t).
std::vector<StampedPose> ToOtherFrame(const std::vector<StampedPose>& traj,
                                      const Eigen::Isometry3d& T_gt_est, double scale = 1.0) {
  std::vector<StampedPose> out = traj;
  const Eigen::Isometry3d T_est_gt = T_gt_est.inverse();
  for (StampedPose& s : out) {
    s.pose.translation = (T_est_gt * s.pose.translation) / scale;
    s.pose.rotation = Eigen::Quaterniond(T_est_gt.linear()) * s.pose.rotation;
  }
  return out;
}

TEST(TrajectoryMetricsTest, RecoversAKnownTransformExactly) {
  const auto gt = MakeGroundTruth(500, 10);
  const auto est = ToOtherFrame(gt, SomeTransform());
  auto r = EvaluateTrajectory(est, gt, TrajectoryEvalOptions{});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->overall.matched_pairs, 500);
  EXPECT_EQ(r->overall.unmatched_estimates, 0);
  EXPECT_LT(r->overall.ate.max, 1e-9);
  EXPECT_LT(r->overall.ate_rotation_deg.max, 1e-6);
  EXPECT_LT(r->overall.rpe.max, 1e-9);
  EXPECT_TRUE(r->alignment.T_gt_est.isApprox(SomeTransform(), 1e-9));
  EXPECT_DOUBLE_EQ(r->alignment.scale, 1.0);
  EXPECT_FALSE(r->alignment.degenerate);

  // Without alignment the same estimate is metres off: the alignment is what removes it.
  TrajectoryEvalOptions none;
  none.alignment = AlignmentKind::kNone;
  auto raw = EvaluateTrajectory(est, gt, none);
  ASSERT_TRUE(raw.ok());
  EXPECT_GT(raw->overall.ate.rmse, 1.0);
}

TEST(TrajectoryMetricsTest, Sim3RecoversScaleAndSe3DoesNot) {
  const auto gt = MakeGroundTruth(500, 10);
  const auto est = ToOtherFrame(gt, SomeTransform(), /*scale=*/0.5);
  TrajectoryEvalOptions sim3;
  sim3.alignment = AlignmentKind::kSim3;
  auto r = EvaluateTrajectory(est, gt, sim3);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_NEAR(r->alignment.scale, 0.5, 1e-9);
  EXPECT_LT(r->overall.ate.max, 1e-9);
  EXPECT_LT(r->overall.rpe.max, 1e-9);

  auto se3 = EvaluateTrajectory(est, gt, TrajectoryEvalOptions{});
  ASSERT_TRUE(se3.ok());
  EXPECT_GT(se3->overall.ate.rmse, 0.3);  // half-size copy of a ~6 m loop
}

TEST(TrajectoryMetricsTest, IsotropicNoiseGivesTheExpectedAte) {
  const double sigma = 0.03;  // m per axis
  const auto gt = MakeGroundTruth(3000, 10);
  auto est = ToOtherFrame(gt, SomeTransform());
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, sigma);
  for (StampedPose& s : est)
    s.pose.translation += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  auto r = EvaluateTrajectory(est, gt, TrajectoryEvalOptions{});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  // E|e|^2 = 3 sigma^2 (the 6 fitted parameters take a negligible share of 9000 residuals).
  EXPECT_NEAR(r->overall.ate.rmse, sigma * std::sqrt(3.0), 0.03 * sigma * std::sqrt(3.0));
  // Mean of a chi distribution with 3 dof: 2 sqrt(2/pi) sigma.
  EXPECT_NEAR(r->overall.ate.mean, 2 * std::sqrt(2 / M_PI) * sigma, 0.03 * sigma);
  EXPECT_LE(r->overall.ate.median, r->overall.ate.max);
  // The alignment is still close to the true one.
  EXPECT_LT((r->alignment.T_gt_est.translation() - SomeTransform().translation()).norm(), 0.01);
}

TEST(TrajectoryMetricsTest, RpeOfConstantDriftEqualsTheDriftPerSegment) {
  // Straight walk at 0.125 m per pose; the estimate drifts sideways 1 cm per pose, so over
  // every 1 m of ground truth (8 poses) it is 8 cm off in relative motion.
  std::vector<StampedPose> gt(200), est(200);
  for (int i = 0; i < 200; ++i) {
    gt[i].t = est[i].t = 10 + 0.1 * i;
    gt[i].pose.translation = Eigen::Vector3d(0.125 * i, 0, 0);
    est[i].pose.translation = Eigen::Vector3d(0.125 * i, 0.01 * i, 0);
  }
  auto r = EvaluateTrajectory(est, gt, TrajectoryEvalOptions{});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->overall.rpe.count, 200 - 8);
  EXPECT_NEAR(r->overall.rpe.rmse, 0.08, 1e-12);
  EXPECT_NEAR(r->overall.rpe.max, 0.08, 1e-12);
  EXPECT_TRUE(r->alignment.degenerate);  // a straight line fixes no rotation about itself
  EXPECT_NEAR(r->overall.ground_truth_path_length, 0.125 * 199, 1e-9);

  TrajectoryEvalOptions two_metres;
  two_metres.segment_length = 2.0;
  auto r2 = EvaluateTrajectory(est, gt, two_metres);
  ASSERT_TRUE(r2.ok());
  EXPECT_NEAR(r2->overall.rpe.rmse, 0.16, 1e-12);
}

TEST(TrajectoryMetricsTest, SessionsAreAlignedJointlyWithOneTransform) {
  const auto gt_a = MakeGroundTruth(400, 10, 100.0);
  const auto gt_b = MakeGroundTruth(300, 10, 500.0, Eigen::Vector3d(8, 1, 0));
  std::vector<TrajectoryPair> sessions = {{ToOtherFrame(gt_a, SomeTransform()), gt_a},
                                          {ToOtherFrame(gt_b, SomeTransform()), gt_b}};
  auto shared = EvaluateTrajectories(sessions, TrajectoryEvalOptions{});
  ASSERT_TRUE(shared.ok()) << shared.status().ToString();
  ASSERT_EQ(shared->sessions.size(), 2u);
  EXPECT_EQ(shared->sessions[0].matched_pairs, 400);
  EXPECT_EQ(shared->sessions[1].matched_pairs, 300);
  EXPECT_EQ(shared->overall.matched_pairs, 700);
  EXPECT_EQ(shared->overall.rpe.count,
            shared->sessions[0].rpe.count + shared->sessions[1].rpe.count);
  EXPECT_LT(shared->overall.ate.max, 1e-9);

  // Session b placed 0.5 m off in the estimate's map: each alone aligns perfectly, but one
  // common transform cannot hide the inconsistency between them.
  Eigen::Isometry3d shifted = SomeTransform();
  shifted.translation() += Eigen::Vector3d(0.5, 0, 0);
  sessions[1].estimate = ToOtherFrame(gt_b, shifted);
  auto joint = EvaluateTrajectories(sessions, TrajectoryEvalOptions{});
  ASSERT_TRUE(joint.ok());
  EXPECT_GT(joint->overall.ate.rmse, 0.15);
  EXPECT_GT(joint->sessions[0].ate.rmse, 0.1);
  EXPECT_GT(joint->sessions[1].ate.rmse, 0.1);
  EXPECT_LT(joint->overall.rpe.max, 1e-9);  // relative motion is still perfect
  auto alone = EvaluateTrajectory(sessions[1].estimate, gt_b, TrajectoryEvalOptions{});
  ASSERT_TRUE(alone.ok());
  EXPECT_LT(alone->overall.ate.max, 1e-9);
}

TEST(TrajectoryMetricsTest, MatchesTimestampsWithinMaxDtOnly) {
  const auto gt = MakeGroundTruth(300, 10);
  auto est = gt;
  for (StampedPose& s : est) s.t += 0.01;
  est.push_back({gt.back().t + 5.0, gt.back().pose});  // after the ground truth ends
  auto r = EvaluateTrajectory(est, gt, TrajectoryEvalOptions{});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->overall.matched_pairs, 300);
  EXPECT_EQ(r->overall.unmatched_estimates, 1);

  for (StampedPose& s : est) s.t += 0.02;  // now 0.03 s off: nothing matches
  auto none = EvaluateTrajectory(est, gt, TrajectoryEvalOptions{});
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(none.status().message().find("same clock"), std::string::npos)
      << none.status().message();

  TrajectoryEvalOptions loose;
  loose.max_dt = 0.04;
  EXPECT_TRUE(EvaluateTrajectory(est, gt, loose).ok());
}

TEST(TrajectoryMetricsTest, InterpolationRemovesTheErrorOfNearestMatching) {
  // Ground truth at 10 Hz moving 1 m/s in a straight line; estimate exact but sampled halfway.
  std::vector<StampedPose> gt(100), est(99);
  for (int i = 0; i < 100; ++i) {
    gt[i].t = 0.1 * i;
    gt[i].pose.translation = Eigen::Vector3d(0.1 * i, 0.02 * i * i * 0.01, 0);
  }
  for (int i = 0; i < 99; ++i) {
    est[i].t = 0.1 * i + 0.05;
    est[i].pose.translation = Eigen::Vector3d(
        0.1 * i + 0.05, 0.5 * (gt[i].pose.translation.y() + gt[i + 1].pose.translation.y()), 0);
  }
  TrajectoryEvalOptions options;
  options.max_dt = 0.06;
  options.alignment = AlignmentKind::kNone;
  auto nearest = EvaluateTrajectory(est, gt, options);
  options.association = AssociationMethod::kInterpolate;
  auto interpolated = EvaluateTrajectory(est, gt, options);
  ASSERT_TRUE(nearest.ok() && interpolated.ok());
  EXPECT_GT(nearest->overall.ate.rmse, 0.04);
  EXPECT_LT(interpolated->overall.ate.max, 1e-9);
}

TEST(TrajectoryMetricsTest, RejectsBadOptionsAndTooFewPairs) {
  const auto gt = MakeGroundTruth(10, 10);
  TrajectoryEvalOptions bad;
  bad.max_dt = 0;
  EXPECT_EQ(EvaluateTrajectory(gt, gt, bad).status().code(), StatusCode::kInvalidArgument);
  bad = {};
  bad.segment_length = -1;
  EXPECT_EQ(EvaluateTrajectory(gt, gt, bad).status().code(), StatusCode::kInvalidArgument);

  const std::vector<StampedPose> two(gt.begin(), gt.begin() + 2);
  auto r = EvaluateTrajectory(two, gt, TrajectoryEvalOptions{});
  EXPECT_EQ(r.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(EvaluateTrajectories({}, {}).status().code(), StatusCode::kInvalidArgument);
}

TEST(TrajectoryMetricsTest, RealVislamEstimateOnEurocV101HasPlausibleError) {
  const std::filesystem::path data = exomap::testing::RealData();
  const auto est_path = data / "euroc_estimates/vislam_V1_01_run0.txt";
  const auto gt_path = data / "euroc_groundtruth/V1_01_easy.txt";
  const std::string missing = exomap::testing::MissingData({est_path, gt_path});
  if (!missing.empty()) GTEST_SKIP() << missing;
  auto est = ReadTum(est_path);
  auto gt = ReadTum(gt_path);
  ASSERT_TRUE(est.ok()) << est.status().ToString();
  ASSERT_TRUE(gt.ok()) << gt.status().ToString();
  auto r = EvaluateTrajectory(*est, *gt, TrajectoryEvalOptions{});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  std::cout << "V1_01 vislam run0: pairs " << r->overall.matched_pairs << ", unmatched "
            << r->overall.unmatched_estimates << ", ATE rmse " << r->overall.ate.rmse
            << " m, RPE(1 m) rmse " << r->overall.rpe.rmse << " m over " << r->overall.rpe.count
            << " segments, gt path " << r->overall.ground_truth_path_length << " m\n";
  EXPECT_GT(r->overall.matched_pairs, 0.9 * est->size());
  EXPECT_GT(r->overall.ate.rmse, 0.005);  // a real estimate is never this good
  EXPECT_LT(r->overall.ate.rmse, 0.3);    // nor metres off when aligned correctly
  EXPECT_LT(r->overall.rpe.rmse, 0.3);
  EXPECT_GT(r->overall.ground_truth_path_length, 40.0);
}

}  // namespace
}  // namespace exomap::core
