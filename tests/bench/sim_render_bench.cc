// Keyframes rendered per second by the simulator's ray-casting renderer (one thread), with
// baselines in the same run: the same scene at 320x240, a whole simulated keyframe (render,
// PNG encoding, submap), and a brute-force ray test over all triangles vs the BVH.
//   build/bench/sim_render_bench --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "sim/renderer.h"
#include "sim/session_sim.h"
#include "sim/world.h"

namespace exomap::sim {
namespace {

const std::filesystem::path kWorld =
    std::filesystem::path(EXOMAP_SOURCE_DIR) / "sim/scenarios/euroc/world.yaml";

// The EuRoC room (furnished, ~9 x 8 m) loaded once per process.
const World& RoomWorld() {
  static const World world = [] {
    auto w = LoadWorldYaml(kWorld);
    return w.ok() ? *w : World{};
  }();
  return world;
}

const Renderer* RoomRenderer() {
  static std::unique_ptr<Renderer> renderer = [] {
    auto r = Renderer::Create(RoomWorld());
    return r.ok() ? std::move(*r) : nullptr;
  }();
  return renderer.get();
}

core::CameraCalibration Camera(int w, int h) {
  core::CameraCalibration c;
  c.width = w;
  c.height = h;
  c.fx = c.fy = 525.0 * w / 640.0;
  c.cx = 0.5 * w - 0.5;
  c.cy = 0.5 * h - 0.5;
  return c;
}

// Camera i of a circle of 64 poses at 1.2 m height, looking outwards and slightly down.
Eigen::Isometry3d CirclePose(int i) {
  const double a = 2 * M_PI * (i % 64) / 64.0;
  Eigen::Matrix3d look;  // optical z forward along the heading, x right, y down
  const Eigen::Vector3d z(std::cos(a) * 0.97, std::sin(a) * 0.97, -0.25);
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  look.col(2) = z.normalized();
  look.col(0) = x;
  look.col(1) = look.col(2).cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = look;
  T.translation() = Eigen::Vector3d(-0.7 + 1.5 * std::cos(a), 0.5 + 1.5 * std::sin(a), 1.2);
  return T;
}

void BM_RenderKeyframe(benchmark::State& state) {
  const Renderer* r = RoomRenderer();
  if (!r) return state.SkipWithError("cannot build the EuRoC room world");
  const core::CameraCalibration cam = Camera(state.range(0), state.range(1));
  DepthNoiseOptions noise;
  int i = 0;
  for (auto _ : state) {
    RenderedView v = r->Render(cam, CirclePose(i), noise, i);
    benchmark::DoNotOptimize(v.color.data);
    ++i;
  }
  state.counters["keyframes_per_s"] = benchmark::Counter(i, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderKeyframe)->Args({640, 480})->Args({320, 240})->Unit(benchmark::kMillisecond);

// A whole session keyframe: render, noise, PNG encoding, submap (SimulateSession's work).
void BM_SimulateSession20Keyframes(benchmark::State& state) {
  const Renderer* r = RoomRenderer();
  if (!r) return state.SkipWithError("cannot build the EuRoC room world");
  Trajectory base;
  for (int k = 0; k <= 200; ++k) {  // 6 m straight at 1.2 m height: 20 keyframes at 0.3 m
    StampedPose p;
    p.t = 0.05 * k;
    p.pose.translation = Eigen::Vector3d(-3.5 + 0.03 * k, 0.5, 1.0);
    base.push_back(p);
  }
  SessionSimOptions so;
  so.camera = DefaultThighCamera(640, 480);
  int keyframes = 0;
  for (auto _ : state) {
    auto s = SimulateSession(*r, RoomWorld(), base, so);
    if (!s.ok()) return state.SkipWithError(s.status().message().c_str());
    keyframes += static_cast<int>(s->session.keyframes.size());
  }
  state.counters["keyframes_per_s"] = benchmark::Counter(keyframes, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulateSession20Keyframes)->Unit(benchmark::kMillisecond);

// Möller-Trumbore over every triangle: the baseline the BVH must beat.
double BruteForceRay(const Mesh& m, const Eigen::Vector3f& o, const Eigen::Vector3f& d) {
  float best = -1;
  for (const Eigen::Vector3i& t : m.triangles) {
    const Eigen::Vector3f& a = m.vertices[t[0]];
    const Eigen::Vector3f e1 = m.vertices[t[1]] - a, e2 = m.vertices[t[2]] - a;
    const Eigen::Vector3f p = d.cross(e2);
    const float det = e1.dot(p);
    if (std::abs(det) < 1e-9f) continue;
    const Eigen::Vector3f s = o - a;
    const float u = s.dot(p) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3f q = s.cross(e1);
    const float v = d.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    const float dist = e2.dot(q) / det;
    if (dist > 1e-6f && (best < 0 || dist < best)) best = dist;
  }
  return best;
}

// Rays of a 64 x 48 image from a circle pose.
std::vector<Eigen::Vector3f> Rays(const Eigen::Isometry3d& T, Eigen::Vector3f* origin) {
  const core::CameraCalibration c = Camera(64, 48);
  std::vector<Eigen::Vector3f> rays;
  for (int v = 0; v < c.height; ++v) {
    for (int u = 0; u < c.width; ++u) {
      const Eigen::Vector3d dir((u - c.cx) / c.fx, (v - c.cy) / c.fy, 1.0);
      rays.push_back((T.linear() * dir.normalized()).cast<float>());
    }
  }
  *origin = T.translation().cast<float>();
  return rays;
}

void BM_Rays(benchmark::State& state) {
  const Renderer* r = RoomRenderer();
  if (!r) return state.SkipWithError("cannot build the EuRoC room world");
  const bool brute = state.range(0) == 1;
  int64_t rays = 0, i = 0;
  double checksum = 0;
  for (auto _ : state) {
    Eigen::Vector3f o;
    const std::vector<Eigen::Vector3f> dirs = Rays(CirclePose(static_cast<int>(i++)), &o);
    for (const auto& d : dirs) {
      checksum += brute ? BruteForceRay(r->mesh(), o, d)
                        : r->CastRay(o.cast<double>(), d.cast<double>());
    }
    rays += static_cast<int64_t>(dirs.size());
  }
  benchmark::DoNotOptimize(checksum);
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(rays),
                                                    benchmark::Counter::kIsRate);
  state.counters["triangles"] = static_cast<double>(r->mesh().triangles.size());
  state.SetLabel(brute ? "brute force, all triangles" : "Embree BVH (Renderer::CastRay)");
}
BENCHMARK(BM_Rays)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace exomap::sim

BENCHMARK_MAIN();
