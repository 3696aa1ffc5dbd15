#include "sim/tum_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "tests/missing_data.h"

namespace exomap::sim {
namespace {

const std::filesystem::path kData = exomap::testing::RealData();

TEST(TumIoTest, ParsesCommentsHeaderAndScientificNumbers) {
  std::istringstream in(
      "# a comment\n"
      "timestamp tx ty tz qx qy qz qw\n"
      "\n"
      "1.0 1 2 3 0 0 0 1\n"
      "2.5e+00 4.0e+00 5 6 0 0 0.7071068 0.7071068\n");
  auto traj = ParseTum(in, "mem");
  ASSERT_TRUE(traj.ok()) << traj.status().ToString();
  ASSERT_EQ(traj->size(), 2u);
  EXPECT_DOUBLE_EQ((*traj)[1].t, 2.5);
  EXPECT_DOUBLE_EQ((*traj)[1].pose.translation.x(), 4.0);
  EXPECT_NEAR((*traj)[1].pose.rotation.w(), std::sqrt(0.5), 1e-6);
}

TEST(TumIoTest, RejectsMalformedLinesWithLineNumber) {
  std::istringstream short_line("1 2 3 4 0 0 0 1\n2 1 2 3\n");
  auto a = ParseTum(short_line, "walk.txt");
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("walk.txt:2"), std::string::npos) << a.status().message();

  std::istringstream backwards("2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n");
  EXPECT_FALSE(ParseTum(backwards, "b").ok());
  std::istringstream zero_q("1 0 0 0 0 0 0 0\n");
  EXPECT_FALSE(ParseTum(zero_q, "q").ok());
  std::istringstream empty("# nothing\n");
  EXPECT_FALSE(ParseTum(empty, "e").ok());
  EXPECT_EQ(ReadTum("/nonexistent/x.txt").status().code(), core::StatusCode::kNotFound);
}

TEST(TumIoTest, WriteThenReadRoundTripsExactly) {
  Trajectory traj;
  for (int i = 0; i < 5; ++i) {
    StampedPose sp;
    sp.t = 1403715273.26214 + 0.05 * i;
    sp.pose.translation = Eigen::Vector3d(0.1 * i, -1.0 / 3.0, 2.0 * i);
    sp.pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d(1, 2, 3).normalized()));
    traj.push_back(sp);
  }
  std::stringstream buf;
  WriteTum(buf, traj);
  auto back = ParseTum(buf, "buf");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), traj.size());
  for (size_t i = 0; i < traj.size(); ++i) {
    EXPECT_EQ((*back)[i].t, traj[i].t);
    EXPECT_EQ((*back)[i].pose.translation, traj[i].pose.translation);
    EXPECT_NEAR((*back)[i].pose.rotation.angularDistance(traj[i].pose.rotation), 0, 1e-12);
  }
}

TEST(TumIoTest, InterpolatesLinearlyAndSlerps) {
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

TEST(TumIoTest, ReadsRealEurocFilesWithTheirPathLengths) {
  const std::string missing = exomap::testing::MissingData({kData / "euroc_groundtruth"});
  if (!missing.empty()) GTEST_SKIP() << missing << "; skipping the EuRoC check";
  auto gt = ReadTum(kData / "euroc_groundtruth" / "V1_02_medium.txt");
  ASSERT_TRUE(gt.ok()) << gt.status().ToString();
  EXPECT_NEAR(PathLength(*gt), 75.9, 1.0);  // paper's Table I
  auto est = ReadTum(kData / "euroc_estimates" / "vinsmono_V2_01.txt");  // "%.18e", header
  ASSERT_TRUE(est.ok()) << est.status().ToString();
  EXPECT_GT(est->size(), 2000u);
  auto est2 = ReadTum(kData / "euroc_estimates" / "vislam_V1_01_run0.txt");  // no header
  ASSERT_TRUE(est2.ok()) << est2.status().ToString();
  EXPECT_GT(est2->size(), 2000u);
}

}  // namespace
}  // namespace exomap::sim
