// Registration stage timings: SIFT (and ORB as the baseline) per image, matching, PnP-RANSAC,
// refinement, stereo depth, feature blobs. Uses the real EuRoC loop pair img_0 <- img_1 when
// the real-data folder (EXOMAP_DATA_DIR, see docs/benchmarks.md) has it, else a synthetic textured plane.
//   build-<you>/bench/registration_bench

#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/registration/features.h"
#include "core/registration/pnp_registration.h"
#include "core/registration/stereo_depth.h"
#include "tests/core/registration/synthetic_scene.h"
#include "tests/missing_data.h"

namespace reg = exomap::core::registration;
namespace fs = std::filesystem;

namespace {

// The inputs of one registration, built once.
struct Fixture {
  bool real = false;
  cv::Mat candidate_left, candidate_right, query_left;  // raw images (real) or rendered
  reg::StereoRectification rect;
  cv::Mat candidate_image, query_image, candidate_depth;  // rectified / pinhole
  reg::PinholeCamera camera;
  reg::ImageFeatures candidate, query;
};

bool LoadEuroc(Fixture* f) {
  const fs::path data = exomap::testing::RealData() / "euroc_images";
  const fs::path pairs = data / "loop_pairs";
  if (!fs::exists(pairs / "left_img_0.png")) return false;
  reg::StereoCalibration c;
  c.width = 752;
  c.height = 480;
  // EuRoC V1_01 cam0 / cam1 (sensor.yaml).
  c.K_left = cv::Matx33d(458.654, 0, 367.215, 0, 457.296, 248.375, 0, 0, 1);
  c.K_right = cv::Matx33d(457.587, 0, 379.999, 0, 456.134, 255.238, 0, 0, 1);
  c.dist_left = (cv::Mat_<double>(1, 4) << -0.28340811, 0.07395907, 0.00019359, 1.76187114e-05);
  c.dist_right = (cv::Mat_<double>(1, 4) << -0.28368365, 0.07451284, -0.00010473, -3.55590700e-05);
  Eigen::Matrix4d l, r;
  l << 0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975, 0.999557249008,
      0.0149672133247, 0.025715529948, -0.064676986768, -0.0257744366974, 0.00375618835797,
      0.999660727178, 0.00981073058949, 0, 0, 0, 1;
  r << 0.0125552670891, -0.999755099723, 0.0182237714554, -0.0198435579556, 0.999598781151,
      0.0130119051815, 0.0251588363115, 0.0453689425024, -0.0253898008918, 0.0179005838253,
      0.999517347078, 0.00786212447038, 0, 0, 0, 1;
  c.T_base_left.matrix() = l;
  c.T_base_right.matrix() = r;
  auto rect = reg::BuildStereoRectification(c);
  if (!rect.ok()) return false;
  f->rect = *rect;
  f->candidate_left = cv::imread((pairs / "left_img_0.png").string(), cv::IMREAD_GRAYSCALE);
  f->candidate_right = cv::imread((pairs / "right_img_0.png").string(), cv::IMREAD_GRAYSCALE);
  f->query_left = cv::imread((pairs / "left_img_1.png").string(), cv::IMREAD_GRAYSCALE);
  auto depth = reg::ComputeStereoDepth(f->candidate_left, f->candidate_right, f->rect);
  auto query = reg::RectifyLeft(f->query_left, f->rect);
  if (!depth.ok() || !query.ok()) return false;
  f->candidate_image = depth->left_rectified;
  f->candidate_depth = depth->depth;
  f->query_image = *query;
  f->camera = f->rect.rectified_left;
  f->real = true;
  return true;
}

void MakeSynthetic(Fixture* f) {
  reg::testing::TexturedPlane plane;
  plane.texture = reg::testing::RandomTexture(1536, 1);
  plane.extent = 6.0;
  f->camera = reg::testing::TestCamera();
  f->candidate_image = reg::testing::Render(plane, f->camera, Eigen::Isometry3d::Identity());
  f->query_image = reg::testing::Render(
      plane, f->camera, reg::testing::MakePose({0.3, -0.1, 0.2}, {0.2, 1, 0.1}, 8.0));
  f->candidate_depth = reg::testing::RenderDepth(plane, f->camera);
}

const Fixture& GetFixture() {
  static const Fixture* fixture = [] {
    auto* f = new Fixture;
    if (!LoadEuroc(f)) MakeSynthetic(f);
    f->candidate = *reg::ExtractSift(f->candidate_image);
    f->query = *reg::ExtractSift(f->query_image);
    return f;
  }();
  return *fixture;
}

void Label(benchmark::State& state) {
  state.SetLabel(GetFixture().real ? "EuRoC V1_01 loop pair 0<-1" : "synthetic plane");
}

void BM_SiftExtract(benchmark::State& state) {
  const Fixture& f = GetFixture();
  reg::SiftOptions options;
  options.max_features = static_cast<int>(state.range(0));
  size_t n = 0;
  for (auto _ : state) n = reg::ExtractSift(f.query_image, options)->size();
  state.counters["keypoints"] = static_cast<double>(n);
  Label(state);
}
BENCHMARK(BM_SiftExtract)->Arg(1000)->Arg(1500)->Unit(benchmark::kMillisecond);

void BM_OrbExtract(benchmark::State& state) {
  const Fixture& f = GetFixture();
  cv::Ptr<cv::ORB> orb = cv::ORB::create(1000);
  std::vector<cv::KeyPoint> kp;
  cv::Mat desc;
  for (auto _ : state) {
    kp.clear();
    orb->detectAndCompute(f.query_image, cv::noArray(), kp, desc);
  }
  state.counters["keypoints"] = static_cast<double>(kp.size());
  Label(state);
}
BENCHMARK(BM_OrbExtract)->Unit(benchmark::kMillisecond);

// One whole Register() call; counters give its steps (matching includes depth lookup).
void BM_Register(benchmark::State& state) {
  const Fixture& f = GetFixture();
  double matching = 0, pnp = 0, refine = 0;
  reg::RegistrationResult r;
  for (auto _ : state) {
    r = reg::Register(f.query, f.camera, f.candidate, f.candidate_depth, f.camera);
    matching += r.diagnostics.matching_ms;
    pnp += r.diagnostics.pnp_ms;
    refine += r.diagnostics.refine_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["matching_ms"] = matching / n;
  state.counters["pnp_ransac_ms"] = pnp / n;
  state.counters["refine_ms"] = refine / n;
  state.counters["inliers"] = r.inliers;
  state.counters["matches"] = r.diagnostics.matches_with_depth;
  Label(state);
}
BENCHMARK(BM_Register)->Unit(benchmark::kMillisecond);

void BM_StereoDepth(benchmark::State& state) {
  const Fixture& f = GetFixture();
  if (!f.real) {
    state.SkipWithError("needs the EuRoC stereo pair");
    return;
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        reg::ComputeStereoDepth(f.candidate_left, f.candidate_right, f.rect)->valid_fraction);
  }
  Label(state);
}
BENCHMARK(BM_StereoDepth)->Unit(benchmark::kMillisecond);

void BM_FeatureBlobRoundTrip(benchmark::State& state) {
  const Fixture& f = GetFixture();
  size_t bytes = 0;
  for (auto _ : state) {
    const std::string blob = reg::SerializeFeatures(f.candidate);
    bytes = blob.size();
    benchmark::DoNotOptimize(reg::DeserializeFeatures(blob)->size());
  }
  state.counters["blob_bytes"] = static_cast<double>(bytes);
  Label(state);
}
BENCHMARK(BM_FeatureBlobRoundTrip)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
