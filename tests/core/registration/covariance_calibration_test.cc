// The registration covariance is calibrated (RegistrationOptions::pixel_variance_scale):
// on rendered pairs with known truth and known depth noise its NEES must be that of a
// consistent estimator, and the uncalibrated one must not be.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "core/registration/features.h"
#include "core/registration/pnp_registration.h"
#include "tests/core/registration/synthetic_scene.h"

namespace exomap::core::registration {
namespace {

using testing::MakePose;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// The simulator's axial depth noise (sim/renderer.h), metres at depth z.
double KinectDepthSigma(double z) { return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4); }

// A textured plane seen by the candidate camera, with noisy depth and its features.
struct NoisyScene {
  testing::TexturedPlane plane;
  PinholeCamera cam = testing::TestCamera();
  cv::Mat depth;
  ImageFeatures features;
};

NoisyScene MakeNoisyScene(uint64_t seed) {
  NoisyScene s;
  s.plane = testing::TiltedPlane(seed);
  s.depth = testing::RenderDepth(s.plane, s.cam);
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  for (int r = 0; r < s.depth.rows; ++r) {
    for (int c = 0; c < s.depth.cols; ++c) {
      float& z = s.depth.at<float>(r, c);
      if (z > 0) z += static_cast<float>(KinectDepthSigma(z) * g(rng));
    }
  }
  auto f = ExtractSift(testing::Render(s.plane, s.cam, Eigen::Isometry3d::Identity()));
  EXPECT_TRUE(f.ok()) << f.status().ToString();
  s.features = f.ok() ? *f : ImageFeatures{};
  return s;
}

// e^T C^-1 e with e the right-perturbation error of `estimate` against `truth`.
double Nees(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth, const Matrix6d& c) {
  const Eigen::Isometry3d e = estimate.inverse() * truth;
  const Eigen::AngleAxisd aa(e.rotation());
  Vector6d d;
  d << e.translation(), aa.axis() * aa.angle();
  return d.dot(c.ldlt().solve(d));
}

RegistrationOptions Uncalibrated() {
  RegistrationOptions o;
  o.pixel_variance_scale = 1;
  o.min_pixel_stddev = 0;
  return o;
}

TEST(CovarianceCalibrationTest, NeesOfRenderedPairsIsConsistent) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  double calibrated = 0, uncalibrated = 0;
  int pairs = 0;
  for (uint64_t seed : {1, 2, 3}) {
    const NoisyScene scene = MakeNoisyScene(seed);
    for (int k = 0; k < 6; ++k) {
      const Eigen::Isometry3d truth = MakePose({0.3 * u(rng), 0.15 * u(rng), 0.3 * u(rng)},
                                               {u(rng), u(rng), u(rng)}, 6.0 * u(rng));
      auto query = ExtractSift(testing::Render(scene.plane, scene.cam, truth));
      ASSERT_TRUE(query.ok());
      const RegistrationResult r =
          Register(*query, scene.cam, scene.features, scene.depth, scene.cam);
      const RegistrationResult r0 =
          Register(*query, scene.cam, scene.features, scene.depth, scene.cam, Uncalibrated());
      if (!r.ok() || !r0.ok()) continue;
      ++pairs;
      calibrated += Nees(r.T_candidate_query, truth, r.covariance_camera);
      uncalibrated += Nees(r0.T_candidate_query, truth, r0.covariance_camera);
    }
  }
  ASSERT_GE(pairs, 12);
  calibrated /= pairs;
  uncalibrated /= pairs;
  std::printf("%d rendered pairs: mean NEES %.1f calibrated, %.1f uncalibrated (consistent: 6)\n",
              pairs, calibrated, uncalibrated);
  // Within 0.5-2x the dimension; measured 4.3 calibrated, 28 uncalibrated.
  EXPECT_GT(calibrated, 3.0);
  EXPECT_LT(calibrated, 12.0);
  EXPECT_GT(uncalibrated, 12.0);
}

TEST(CovarianceCalibrationTest, ScaleMultipliesThePixelCovariance) {
  const NoisyScene scene = MakeNoisyScene(4);
  const Eigen::Isometry3d truth = MakePose({0.2, -0.05, 0.15}, {0.2, 1, 0.1}, 5.0);
  auto query = ExtractSift(testing::Render(scene.plane, scene.cam, truth));
  ASSERT_TRUE(query.ok());
  RegistrationOptions once = Uncalibrated(), twice = Uncalibrated();
  twice.pixel_variance_scale = 2;
  const RegistrationResult a = Register(*query, scene.cam, scene.features, scene.depth, scene.cam, once);
  const RegistrationResult b =
      Register(*query, scene.cam, scene.features, scene.depth, scene.cam, twice);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(a.T_base.isApprox(b.T_base));
  EXPECT_TRUE((2.0 * a.covariance_base).isApprox(b.covariance_base, 1e-9));
}

TEST(CovarianceCalibrationTest, OptionsRefuseBadCalibration) {
  std::string why;
  EXPECT_TRUE(RegistrationOptions{}.IsValid(&why)) << why;
  RegistrationOptions o;
  o.pixel_variance_scale = 0;
  EXPECT_FALSE(o.IsValid(&why));
  o = RegistrationOptions{};
  o.pixel_variance_scale = std::nan("");
  EXPECT_FALSE(o.IsValid(&why));
  o = RegistrationOptions{};
  o.min_pixel_stddev = -0.1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("pixel"), std::string::npos) << why;
}

}  // namespace
}  // namespace exomap::core::registration
