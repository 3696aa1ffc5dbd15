// Real EuRoC V1_01 loop closures: stereo depth + SIFT + PnP-RANSAC + refinement against the
// corrected ground truth. Skips when the real-data folder (EXOMAP_DATA_DIR, see docs/benchmarks.md) lacks it.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include "core/io/tum.h"
#include "core/registration/features.h"
#include "core/registration/pnp_registration.h"
#include "core/registration/stereo_depth.h"
#include "import/euroc_rig.h"
#include "tests/core/registration/synthetic_scene.h"
#include "tests/missing_data.h"

namespace exomap::core::registration {
namespace {

namespace fs = std::filesystem;

const fs::path kData = exomap::testing::RealData();

// Ground-truth body poses keyed by time in milliseconds (EuRoC stamps are whole ms); empty
// when the file cannot be read.
std::map<int64_t, Eigen::Isometry3d> TruthByMs(const fs::path& file) {
  std::map<int64_t, Eigen::Isometry3d> poses;
  auto read = core::ReadTum(file);
  if (!read.ok()) return poses;
  for (const core::StampedPose& p : *read) poses[std::llround(p.t * 1000.0)] = p.pose.ToIsometry();
  return poses;
}

struct LoopPair {
  int candidate, query;
  int64_t candidate_ms, query_ms;
};

TEST(EurocLoopTest, RecoversRelativeBodyPoseOfRealLoopClosures) {
  const fs::path pairs = kData / "euroc_images" / "loop_pairs";
  const fs::path gt_file = kData / "euroc_groundtruth" / "V1_01_easy.txt";
  const fs::path cams = kData / "euroc_images" / "V1_01_start";
  const std::string missing =
      exomap::testing::MissingData({pairs / "left_img_0.png", gt_file, cams / "cam1" / "sensor.yaml"});
  if (!missing.empty()) GTEST_SKIP() << missing;
  StatusOr<StereoCalibration> calib = import::ReadEurocRig(cams);
  ASSERT_TRUE(calib.ok()) << calib.status().ToString();
  auto rect = BuildStereoRectification(*calib);
  ASSERT_TRUE(rect.ok()) << rect.status().ToString();
  const auto gt = TruthByMs(gt_file);
  ASSERT_FALSE(gt.empty());

  const std::vector<LoopPair> loops = {{0, 1, 1403715386762, 1403715288312},
                                       {2, 3, 1403715400762, 1403715400262}};
  for (const LoopPair& loop : loops) {
    SCOPED_TRACE("candidate img_" + std::to_string(loop.candidate) + ", query img_" +
                 std::to_string(loop.query));
    auto read = [&](const char* side, int i) {
      return cv::imread(
          (pairs / (std::string(side) + "_img_" + std::to_string(i) + ".png")).string(),
          cv::IMREAD_GRAYSCALE);
    };
    auto cand =
        ComputeStereoDepth(read("left", loop.candidate), read("right", loop.candidate), *rect);
    ASSERT_TRUE(cand.ok()) << cand.status().ToString();
    auto query_image = RectifyLeft(read("left", loop.query), *rect);
    ASSERT_TRUE(query_image.ok()) << query_image.status().ToString();
    auto cand_features = ExtractSift(cand->left_rectified);
    auto query_features = ExtractSift(*query_image);
    ASSERT_TRUE(cand_features.ok() && query_features.ok());

    const PinholeCamera& cam = rect->rectified_left;
    const RegistrationResult r = Register(*query_features, cam, *cand_features, cand->depth, cam);
    ASSERT_TRUE(r.ok()) << r.status.ToString();

    ASSERT_TRUE(gt.count(loop.candidate_ms) && gt.count(loop.query_ms)) << "no ground truth";
    const Eigen::Isometry3d truth = gt.at(loop.candidate_ms).inverse() * gt.at(loop.query_ms);
    const auto [dt, dr] = testing::PoseError(truth, r.T_base);
    const RegistrationDiagnostics& d = r.diagnostics;
    std::printf(
        "EuRoC img_%d <- img_%d: %d matches, %d with depth, %d inliers, rms %.2f px, "
        "error %.1f mm / %.3f deg, sd %.1f mm / %.3f deg\n",
        loop.candidate, loop.query, d.matches, d.matches_with_depth, r.inliers,
        d.rms_reprojection_px, dt * 1000, dr,
        1000 * std::sqrt(r.covariance_base.topLeftCorner<3, 3>().trace()),
        std::sqrt(r.covariance_base.bottomRightCorner<3, 3>().trace()) * 180 / M_PI);
    EXPECT_LT(dt, 0.03);
    EXPECT_LT(dr, 1.0);
    // Consistency of the covariance with the actual error (chi^2 of 6 dof: ~6 when honest),
    // with the calibrated pixel noise (depth exact) and with SGBM disparity noise of 0.5 px
    // added (docs/benchmarks.md, "Registration covariance").
    RegistrationOptions with_depth_noise;
    with_depth_noise.depth_stddev_coefficient = StereoDepthStddevCoefficient(*rect, 0.5);
    const RegistrationResult rd =
        Register(*query_features, cam, *cand_features, cand->depth, cam, with_depth_noise);
    ASSERT_TRUE(rd.ok()) << rd.status.ToString();
    const Eigen::Isometry3d e = r.T_base.inverse() * truth;
    const Eigen::AngleAxisd aa(e.rotation());
    Eigen::Matrix<double, 6, 1> delta;
    delta << e.translation(), aa.axis() * aa.angle();
    std::printf(
        "  chi2 of the error: %.0f (calibrated pixel noise), %.1f (with depth noise too, sd "
        "%.1f mm)\n",
        delta.dot(r.covariance_base.inverse() * delta),
        delta.dot(rd.covariance_base.inverse() * delta),
        1000 * std::sqrt(rd.covariance_base.topLeftCorner<3, 3>().trace()));
  }
}

}  // namespace
}  // namespace exomap::core::registration
