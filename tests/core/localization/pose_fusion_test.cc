// The consensus of Localize: agreeing hypotheses are fused, a lone weak one or a rival place
// gives no answer, and the fused pose is the information-weighted mean.

#include "core/localization/pose_fusion.h"

#include <gtest/gtest.h>

namespace exomap::core::localization {
namespace {

Eigen::Isometry3d At(double x, double y, double yaw = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0);
  return T;
}

PoseHypothesis Hypothesis(int query, int64_t vertex, const Eigen::Isometry3d& T, int inliers,
                          double sigma = 0.05) {
  PoseHypothesis h;
  h.query_index = query;
  h.session_id = "s";
  h.vertex_id = vertex;
  h.T_map_odom = T;
  h.covariance = Matrix6d::Identity() * sigma * sigma;
  h.inliers = inliers;
  return h;
}

TEST(PoseFusionTest, TwoAgreeingRegistrationsOfOneKeyframeAreFused) {
  const FusedPose fused =
      FuseHypotheses({Hypothesis(0, 1, At(1.0, 2.0), 40), Hypothesis(0, 2, At(1.1, 2.0), 40)}, 1);
  ASSERT_TRUE(fused.ok()) << fused.reason;
  EXPECT_NEAR(fused.T_map_odom.translation().x(), 1.05, 1e-6);
  EXPECT_EQ(fused.members.size(), 2u);
  EXPECT_EQ(fused.inliers, 80);
  // Two equal, independent measurements halve the variance.
  EXPECT_NEAR(fused.covariance(0, 0), 0.05 * 0.05 / 2, 1e-9);
}

TEST(PoseFusionTest, ALoneWeakRegistrationIsNotAnAnswer) {
  const FusedPose fused = FuseHypotheses({Hypothesis(0, 1, At(1, 2), 40)}, 1);
  EXPECT_EQ(fused.failure, FusionFailure::kTooLittleSupport);
  EXPECT_NE(fused.reason.find("40 inliers"), std::string::npos) << fused.reason;
}

TEST(PoseFusionTest, ALoneStrongRegistrationIsAnAnswer) {
  const FusedPose fused = FuseHypotheses({Hypothesis(0, 1, At(1, 2), 120)}, 1);
  EXPECT_TRUE(fused.ok()) << fused.reason;
}

TEST(PoseFusionTest, TwoPlacesOfComparableSupportAreAmbiguous) {
  const FusedPose fused = FuseHypotheses({Hypothesis(0, 1, At(1, 2), 60), Hypothesis(0, 2, At(1, 2), 60),
                                          Hypothesis(0, 3, At(8, 2), 50), Hypothesis(0, 4, At(8, 2), 50)},
                                         1);
  EXPECT_EQ(fused.failure, FusionFailure::kAmbiguous);
}

TEST(PoseFusionTest, AWeakOutlierDoesNotSpoilAStrongCluster) {
  const FusedPose fused = FuseHypotheses({Hypothesis(0, 1, At(1, 2), 90), Hypothesis(1, 2, At(1, 2), 90),
                                          Hypothesis(2, 3, At(6, 0), 31)},
                                         3);
  ASSERT_TRUE(fused.ok()) << fused.reason;
  EXPECT_NEAR(fused.T_map_odom.translation().x(), 1.0, 1e-9);
  EXPECT_EQ(fused.members.size(), 2u);
}

TEST(PoseFusionTest, SeveralKeyframesMustAgreeAcrossKeyframes) {
  // Strong, but from one of three query keyframes only.
  const FusedPose fused =
      FuseHypotheses({Hypothesis(2, 1, At(1, 2), 200), Hypothesis(2, 2, At(1, 2), 200)}, 3);
  EXPECT_EQ(fused.failure, FusionFailure::kTooLittleSupport);
}

TEST(PoseFusionTest, RotationBeyondTheGateDisagrees) {
  FusionOptions options;
  EXPECT_TRUE(Agree(At(0, 0, 0), At(0.1, 0, 0.04), options));
  EXPECT_FALSE(Agree(At(0, 0, 0), At(0, 0, 0.1), options));
  EXPECT_FALSE(Agree(At(0, 0, 0), At(0.3, 0, 0), options));
}

TEST(PoseFusionTest, WeightedMeanFollowsTheMoreCertainPose) {
  Eigen::Isometry3d mean;
  Matrix6d covariance;
  WeightedMean({At(0, 0), At(1, 0)}, {Matrix6d::Identity() * 1.0, Matrix6d::Identity() * 0.25},
               &mean, &covariance);
  EXPECT_NEAR(mean.translation().x(), 0.8, 1e-6);  // weights 1 and 4
  EXPECT_NEAR(covariance(0, 0), 0.2, 1e-9);
}

TEST(PoseFusionTest, InvalidOptionsAreRefused) {
  FusionOptions options;
  options.ambiguity_ratio = 0;
  EXPECT_FALSE(options.Validate().ok());
  EXPECT_TRUE(FusionOptions().Validate().ok());
}

}  // namespace
}  // namespace exomap::core::localization
