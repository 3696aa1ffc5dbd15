#include "sim/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "tests/missing_data.h"

namespace exomap::sim {
namespace {

TEST(TrajectoryTest, InterpolatesLinearlyAndSlerps) {
  Trajectory traj(2);
  traj[0].t = 10;
  traj[1].t = 12;
  traj[1].pose.translation = Eigen::Vector3d(2, 0, -4);
  traj[1].pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()));
  auto mid = InterpolatePose(traj, 10.5);
  ASSERT_TRUE(mid.ok());
  EXPECT_TRUE(mid->translation.isApprox(Eigen::Vector3d(0.5, 0, -1)));
  EXPECT_NEAR(mid->rotation.angularDistance(Eigen::Quaterniond::Identity()), 0.25, 1e-9);
  EXPECT_FALSE(InterpolatePose(traj, 9.0).ok());
  EXPECT_FALSE(InterpolatePose(traj, 12.1).ok());
  EXPECT_TRUE(InterpolatePose(traj, 12.0).ok());
  // Quaternions of opposite sign are the same rotation: no detour through 180 degrees.
  traj[1].pose.rotation.coeffs() *= -1;
  auto mid2 = InterpolatePose(traj, 11.0);
  ASSERT_TRUE(mid2.ok());
  EXPECT_NEAR(mid2->rotation.angularDistance(Eigen::Quaterniond::Identity()), 0.5, 1e-9);
}

TEST(TrajectoryTest, InterpolateAtFailsOnTheFirstTimeOutOfRange) {
  Trajectory traj(2);
  traj[1].t = 1;
  traj[1].pose.translation = Eigen::Vector3d(1, 0, 0);
  auto at = InterpolateAt(traj, {0.25, 0.75});
  ASSERT_TRUE(at.ok());
  ASSERT_EQ(at->size(), 2u);
  EXPECT_DOUBLE_EQ((*at)[1].t, 0.75);
  EXPECT_DOUBLE_EQ((*at)[1].pose.translation.x(), 0.75);
  EXPECT_FALSE(InterpolateAt(traj, {0.5, 2.0}).ok());
}

TEST(TrajectoryTest, RealEurocFlightHasThePapersPathLength) {
  const std::filesystem::path file =
      exomap::testing::RealData() / "euroc_groundtruth" / "V1_02_medium.txt";
  const std::string missing = exomap::testing::MissingData({file});
  if (!missing.empty()) GTEST_SKIP() << missing << "; skipping the EuRoC check";
  auto gt = core::ReadTum(file);
  ASSERT_TRUE(gt.ok()) << gt.status().ToString();
  EXPECT_NEAR(PathLength(*gt), 75.9, 1.0);  // paper's Table I
}

}  // namespace
}  // namespace exomap::sim
