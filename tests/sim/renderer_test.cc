#include "sim/renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/features2d.hpp>

#include "sim/session_sim.h"
#include "tests/sim/sim_test_world.h"

namespace exomap::sim {
namespace {

std::unique_ptr<Renderer> MakeRenderer(const World& w) {
  auto r = Renderer::Create(w);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return std::move(*r);
}

// A camera at (x, y, z) looking along the world direction `yaw` (horizontal).
Eigen::Isometry3d LookAlong(double x, double y, double z, double yaw) {
  Eigen::Matrix3d optical;
  optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * optical;
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

TEST(Renderer, KnownRaysHitKnownSurfaces) {
  const auto r = MakeRenderer(testing::TestWorld());
  // Towards the +x wall of the second room (x = 9, thickness 0.1): face at 8.95.
  EXPECT_NEAR(r->CastRay({7.5, 3.5, 1.0}, {1, 0, 0}), 1.45, 1e-4);
  // Straight down to the floor, and up to the ceiling (2.6 m).
  EXPECT_NEAR(r->CastRay({1, 1, 1.0}, {0, 0, -1}), 1.0, 1e-4);
  EXPECT_NEAR(r->CastRay({1, 1, 1.0}, {0, 0, 1}), 1.6, 1e-4);
  // Through the door in the wall at x = 6 (opening y 1.5..2.5 up to 2.1 m) to the far wall.
  EXPECT_NEAR(r->CastRay({5, 2, 1.0}, {1, 0, 0}), 3.95, 1e-4);
  // Above the door the wall is solid: its face is at x = 5.95.
  EXPECT_NEAR(r->CastRay({5, 2, 2.3}, {1, 0, 0}), 0.95, 1e-4);
  // The table top (0.75 m, 0.04 thick) overhangs free floor: a ray down at its edge hits the
  // top, a ray down just beside its leg below the top hits the floor.
  EXPECT_NEAR(r->CastRay({3.55, 2.8, 1.5}, {0, 0, -1}), 0.75, 1e-4);
  EXPECT_NEAR(r->CastRay({3.55, 2.8, 0.70}, {0, 0, -1}), 0.70, 1e-4);
  // A diagonal ray onto the crate's -x face (x = 4.25) from (3, 1, 0.4).
  const Eigen::Vector3d d = Eigen::Vector3d(1.25, 0.1, 0).normalized();
  EXPECT_NEAR(r->CastRay({3, 1, 0.4}, d), Eigen::Vector3d(1.25, 0.1, 0).norm(), 1e-4);
}

TEST(Renderer, ExactDepthImageMatchesAPlane) {
  const auto r = MakeRenderer(testing::TestWorld());
  core::CameraCalibration cam = DefaultThighCamera(160, 120);
  DepthNoiseOptions exact;
  exact.enabled = false;
  // Facing the x = 9 wall from x = 7: depth along the optical axis is 1.95 everywhere on it.
  const RenderedView v = r->Render(cam, LookAlong(7.0, 2.0, 1.2, 0.0), exact, 1);
  int on_wall = 0;
  for (int y = 0; y < v.true_depth.rows; ++y) {
    for (int x = 0; x < v.true_depth.cols; ++x) {
      const float z = v.true_depth.at<float>(y, x);
      if (std::abs(z - 1.95f) < 1e-3f) ++on_wall;
    }
  }
  EXPECT_GT(on_wall, 0.5 * cam.width * cam.height);
  EXPECT_NEAR(v.depth.at<float>(60, 80), 1.95, 1e-3);
}

TEST(Renderer, DepthNoiseFollowsTheModel) {
  const auto r = MakeRenderer(testing::TestWorld());
  core::CameraCalibration cam = DefaultThighCamera(160, 120);
  DepthNoiseOptions noise;
  noise.dropout = 0.0;
  // From the doorway, 3 m from the wall: sigma = 0.0012 + 0.0019 * 2.6^2 = 0.0140 m.
  const RenderedView v = r->Render(cam, LookAlong(5.95, 2.0, 1.2, 0.0), noise, 7);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int y = 0; y < v.depth.rows; ++y) {
    for (int x = 0; x < v.depth.cols; ++x) {
      const float t = v.true_depth.at<float>(y, x), z = v.depth.at<float>(y, x);
      if (std::abs(t - 3.0f) > 1e-3f || z <= 0) continue;
      const double e = z - t;
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  ASSERT_GT(n, 1000);
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sd, DepthSigma(3.0), 0.15 * DepthSigma(3.0));
  EXPECT_NEAR(mean, 0.0, 0.002);
}

TEST(Renderer, DepthMissingFarAndAtGrazingAngles) {
  const auto r = MakeRenderer(testing::TestWorld());
  core::CameraCalibration cam = DefaultThighCamera(160, 120);
  DepthNoiseOptions noise;
  noise.max_range = 2.0;
  const RenderedView v = r->Render(cam, LookAlong(0.5, 2.0, 1.2, 0.0), noise, 3);
  int far_hits = 0, far_valid = 0;
  for (int y = 0; y < v.depth.rows; ++y) {
    for (int x = 0; x < v.depth.cols; ++x) {
      const float t = v.true_depth.at<float>(y, x);
      if (t > 2.1f) {
        ++far_hits;
        far_valid += v.depth.at<float>(y, x) > 0;
      }
    }
  }
  EXPECT_GT(far_hits, 1000);
  EXPECT_EQ(far_valid, 0);
  // Looking along the y = 0 wall (face at y = 0.05) from 0.3 m beside it: the wall's far
  // part is seen at more than 75 degrees from its normal, so it has no depth.
  noise.max_range = 6.0;
  const RenderedView g = r->Render(cam, LookAlong(0.5, 0.35, 1.2, 0.0), noise, 3);
  int right = 0, right_valid = 0;
  for (int y = 0; y < g.true_depth.rows; ++y) {
    for (int x = 0; x < g.true_depth.cols; ++x) {
      const float t = g.true_depth.at<float>(y, x);
      const double lat = (x - cam.cx) / cam.fx * t;  // metres to the right of the axis
      const double up = (y - cam.cy) / cam.fy * t;
      if (t > 1.5f && std::abs(lat - 0.30) < 0.005 && std::abs(up) < 0.5) {
        ++right;
        right_valid += g.depth.at<float>(y, x) > 0;
      }
    }
  }
  EXPECT_GT(right, 10);
  EXPECT_EQ(right_valid, 0);
}

TEST(Renderer, SameSeedSameImagesOtherSeedOtherNoise) {
  const auto r = MakeRenderer(testing::TestWorld());
  core::CameraCalibration cam = DefaultThighCamera(160, 120);
  const auto T = LookAlong(1.0, 1.0, 1.0, 0.4);
  const RenderedView a = r->Render(cam, T, {}, 5), b = r->Render(cam, T, {}, 5),
                     c = r->Render(cam, T, {}, 6);
  EXPECT_EQ(cv::norm(a.color, b.color, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a.depth, c.depth, cv::NORM_INF), 0);
}

TEST(Renderer, StereoRightImageIsShiftedByTheBaseline) {
  const auto r = MakeRenderer(testing::TestWorld());
  core::CameraCalibration cam = DefaultThighCamera(160, 120);
  cam.stereo_baseline = 0.1;
  const RenderedView v = r->Render(cam, LookAlong(7.0, 2.0, 1.2, 0.0), {}, 1, true);
  ASSERT_FALSE(v.right.empty());
  EXPECT_GT(cv::norm(v.color, v.right, cv::NORM_L1), 0);
}

// Mean absolute colour difference (0..255) over the pixels that both views see on a plane
// facing the camera at `depth`; sets *pixels to their count.
double WallDifference(const RenderedView& a, const RenderedView& b, float depth, int* pixels) {
  double sum = 0;
  *pixels = 0;
  for (int y = 0; y < a.color.rows; ++y) {
    for (int x = 0; x < a.color.cols; ++x) {
      if (std::abs(a.true_depth.at<float>(y, x) - depth) > 1e-3f ||
          std::abs(b.true_depth.at<float>(y, x) - depth) > 1e-3f) {
        continue;
      }
      const cv::Vec3b p = a.color.at<cv::Vec3b>(y, x), q = b.color.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) sum += std::abs(p[c] - q[c]);
      ++*pixels;
    }
  }
  return *pixels > 0 ? sum / (3.0 * *pixels) : 0.0;
}

// Two brick walls on parallel lines, both seen from their +y side, same texture, same u.
World ParallelWalls() {
  return *ParseWorldYaml(R"(name: parallel
textures:
  - {id: brick, type: brick, color: [170, 80, 60], seed: 2, tile_size_m: 1.2}
walls:
  - {from: [0, 0], to: [8, 0], texture: brick}
  - {from: [0, 3], to: [8, 3], texture: brick}
)",
                         "parallel walls");
}

// A noise-free 160x120 view of the parallel walls from (x, y) at 1.3 m, facing -y.
RenderedView ViewOfParallelWalls(const Renderer& r, double x, double y) {
  DepthNoiseOptions exact;
  exact.enabled = false;
  return r.Render(DefaultThighCamera(160, 120), LookAlong(x, y, 1.3, -M_PI / 2), exact, 1);
}

TEST(Renderer, AWallDoesNotRepeatItsTile) {
  const auto r = MakeRenderer(ParallelWalls());
  const core::CameraCalibration cam = DefaultThighCamera(160, 120);
  // 0.95 m in front of the face at y = 0.05, then one tile (1.2 m) and two tiles further on.
  const RenderedView here = ViewOfParallelWalls(*r, 2.0, 1.0);
  for (int k = 1; k <= 2; ++k) {
    const RenderedView on = ViewOfParallelWalls(*r, 2.0 + 1.2 * k, 1.0);
    int pixels = 0;
    const double d = WallDifference(here, on, 0.95f, &pixels);
    ASSERT_GT(pixels, cam.width * cam.height / 2);
    EXPECT_GT(d, 15.0) << k << " tiles along the wall look the same (perceptual aliasing)";
  }
  const RenderedView again = ViewOfParallelWalls(*r, 2.0, 1.0);
  EXPECT_EQ(cv::norm(here.color, again.color, cv::NORM_INF), 0);
}

TEST(Renderer, ParallelWallsWithOneTextureLookDifferent) {
  const auto r = MakeRenderer(ParallelWalls());
  const core::CameraCalibration cam = DefaultThighCamera(160, 120);
  const RenderedView first = ViewOfParallelWalls(*r, 2.0, 1.0);
  const RenderedView second = ViewOfParallelWalls(*r, 2.0, 4.0);
  int pixels = 0;
  const double d = WallDifference(first, second, 0.95f, &pixels);
  ASSERT_GT(pixels, cam.width * cam.height / 2);
  EXPECT_GT(d, 15.0) << "the same (u, v) on two walls shows the same pixels";
}

TEST(Renderer, OrbFindsSeveralHundredFeaturesPerFrame) {
  const World w = testing::TestWorld();
  const auto r = MakeRenderer(w);
  const core::CameraCalibration cam = DefaultThighCamera(640, 480);
  auto orb = cv::ORB::create(1000);
  std::vector<int> counts;
  for (int i = 0; i < 5; ++i) {
    const auto T = LookAlong(1.0 + i, 1.2 + 0.3 * i, 1.0, -0.3 + 0.5 * i);
    std::vector<cv::KeyPoint> kp;
    orb->detect(r->Render(cam, T, {}, i).color, kp);
    counts.push_back(static_cast<int>(kp.size()));
  }
  std::nth_element(counts.begin(), counts.begin() + 2, counts.end());
  EXPECT_GE(counts[2], 300) << "median ORB features per 640x480 frame";
}

}  // namespace
}  // namespace exomap::sim
