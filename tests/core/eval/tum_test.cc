#include "core/io/tum.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>

#include "tests/missing_data.h"

namespace exomap::core {
namespace {

StatusOr<std::vector<StampedPose>> Parse(const std::string& text) {
  std::istringstream in(text);
  return ParseTum(in, "traj.txt");
}

TEST(TumTest, SkipsCommentsAndBlankLinesAndNormalisesQuaternions) {
  auto t = Parse(
      "# timestamp tx ty tz qx qy qz qw\n"
      "\n"
      "1.5 1 2 3 0 0 0 2  # trailing comment\n"
      "   \t\n"
      "1.6e0 -1 -2 -3 0 0 1 1\n");
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  ASSERT_EQ(t->size(), 2u);
  EXPECT_DOUBLE_EQ((*t)[0].t, 1.5);
  EXPECT_EQ((*t)[0].pose.translation, Eigen::Vector3d(1, 2, 3));
  EXPECT_DOUBLE_EQ((*t)[0].pose.rotation.w(), 1.0);
  EXPECT_DOUBLE_EQ((*t)[1].t, 1.6);
  EXPECT_NEAR((*t)[1].pose.rotation.norm(), 1.0, 1e-15);
  EXPECT_NEAR((*t)[1].pose.rotation.z(), std::sqrt(0.5), 1e-15);
}

TEST(TumTest, ErrorsNameFileAndLine) {
  auto too_few = Parse("# header\n1 2 3 4 0 0 0\n");
  ASSERT_FALSE(too_few.ok());
  EXPECT_EQ(too_few.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(too_few.status().message().find("traj.txt:2:"), std::string::npos)
      << too_few.status().message();

  auto extra = Parse("1 0 0 0 0 0 0 1 9\n");
  ASSERT_FALSE(extra.ok());
  EXPECT_NE(extra.status().message().find("traj.txt:1:"), std::string::npos);

  auto text = Parse("1 0 0 0 0 0 0 1\n2 0 x 0 0 0 0 1\n");
  ASSERT_FALSE(text.ok());
  EXPECT_NE(text.status().message().find("traj.txt:2:"), std::string::npos);

  auto zero_q = Parse("1 0 0 0 0 0 0 0\n");
  ASSERT_FALSE(zero_q.ok());
  EXPECT_NE(zero_q.status().message().find("quaternion"), std::string::npos);
}

TEST(TumTest, RejectsTimesThatDoNotIncrease) {
  auto t = Parse("1 0 0 0 0 0 0 1\n\n1 1 0 0 0 0 0 1\n");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("traj.txt:3:"), std::string::npos) << t.status().message();
  EXPECT_NE(t.status().message().find("does not increase"), std::string::npos);
}

TEST(TumTest, WriteThenReadGivesTheSameTrajectory) {
  std::vector<StampedPose> original(3);
  for (int i = 0; i < 3; ++i) {
    original[i].t = 1403715273.26214 + 0.05 * i;
    original[i].pose.translation = Eigen::Vector3d(0.1 * i, -1.0 / 3.0, 2e-7 * i);
    original[i].pose.rotation =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * i + 0.1, Eigen::Vector3d(1, 2, 3).normalized()));
  }
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("exomap_tum_test_" + std::to_string(getpid()));
  ASSERT_TRUE(WriteTumFile(path, original).ok());
  auto read = ReadTum(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  ASSERT_EQ(read->size(), original.size());
  for (size_t i = 0; i < original.size(); ++i) {
    EXPECT_EQ((*read)[i].t, original[i].t);
    EXPECT_EQ((*read)[i].pose.translation, original[i].pose.translation);
    EXPECT_NEAR((*read)[i].pose.rotation.angularDistance(original[i].pose.rotation), 0, 1e-15);
  }
}

TEST(TumTest, MissingFileIsNotFoundAndNamesThePath) {
  auto t = ReadTum("/nonexistent/exomap/est.txt");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().code(), StatusCode::kNotFound);
  EXPECT_NE(t.status().message().find("/nonexistent/exomap/est.txt"), std::string::npos);
}

TEST(TumTest, ReadsRealEurocGroundTruthAndBothKindsOfEstimate) {
  const std::filesystem::path data = exomap::testing::RealData();
  const std::string missing = exomap::testing::MissingData(
      {data / "euroc_groundtruth" / "V1_02_medium.txt", data / "euroc_estimates"});
  if (!missing.empty()) GTEST_SKIP() << missing << "; skipping the EuRoC files";
  for (const char* file : {"euroc_groundtruth/V1_02_medium.txt",  // "# timestamp(s) ..." header
                           "euroc_estimates/vinsmono_V2_01.txt",  // "%.18e" numbers
                           "euroc_estimates/vislam_V1_01_run0.txt"}) {  // no header
    auto trajectory = ReadTum(data / file);
    ASSERT_TRUE(trajectory.ok()) << trajectory.status().ToString();
    EXPECT_GT(trajectory->size(), 2000u) << file;
    EXPECT_GT(trajectory->front().t, 1.4e9) << file;  // seconds since 1970, read in full
  }
}

}  // namespace
}  // namespace exomap::core
