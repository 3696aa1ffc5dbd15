// Change-detection cost per merge against the number of sessions already in the map.
// Every session walks the same three-room row (a building revisited day after day, so the
// map's area stays fixed while its history grows), with one crate moved each time.
//   BM_IncrementalMerge/n:  build O_c of session n + DetectChanges(O_l(n-1), O_c)
//                           (what a merge costs when the optimisation moved nothing)
//   BM_NaiveRebuild/n:      re-insert every scan of sessions 1..n into one octree
//                           (the slow answer: what "rebuild from scratch" costs)
//   BM_ReplayAfterMove/n:   session 1 moved: rebuild its octree + ReplayLifelong over all n
//                           kept session octrees (the worst case of the follow policy)
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "core/change/change_detection.h"
#include "tests/core/change/box_scene.h"

namespace exomap::core::change {
namespace {

constexpr int kMaxSessions = 12;
constexpr double kStepDeg = 2.0;

using testing::Box;

// Session k's scans: four sensor positions in each of three closed rooms 7 m apart; the
// crates move a little every session and the sensor positions shift by a few centimetres.
std::vector<PlacedScan> SessionScans(int k) {
  std::vector<PlacedScan> scans;
  for (int room = 0; room < 3; ++room) {
    const double cx = 7.0 * room;
    auto scene = testing::Room(cx, 0);
    scene.push_back(testing::Crate(cx - 1.5 + 0.25 * (k % 8), 1.2));
    scene.push_back(testing::Crate(cx + 1.5, -1.0 + 0.2 * (k % 5)));
    for (const auto& [dx, dy] : std::vector<std::pair<double, double>>{
             {-1.5, -1.5}, {1.5, -1.5}, {-1.0, 0.5}, {1.0, 0.2}}) {
      scans.push_back(
          testing::ScanBoxes(scene, {cx + dx + 0.03 * k, dy, 1.0 + 0.01 * k}, kStepDeg));
    }
  }
  return scans;
}

struct Fixture {
  std::vector<std::vector<PlacedScan>> scans;              // per session
  std::vector<std::unique_ptr<octomap::OcTree>> sessions;  // O_c per session
  std::vector<std::unique_ptr<octomap::OcTree>> lifelong;  // O_l after session k
};

Fixture& Get() {
  static Fixture* f = [] {
    auto* fx = new Fixture();
    for (int k = 0; k < kMaxSessions; ++k) {
      fx->scans.push_back(SessionScans(k));
      fx->sessions.push_back(std::move(BuildSessionOctree(fx->scans.back(), {})).value());
      const octomap::OcTree* prior = k ? fx->lifelong.back().get() : nullptr;
      fx->lifelong.push_back(
          std::move(std::move(DetectChanges(prior, *fx->sessions.back(), {})).value().lifelong));
    }
    return fx;
  }();
  return *f;
}

void BM_IncrementalMerge(benchmark::State& state) {
  Fixture& f = Get();
  const int n = static_cast<int>(state.range(0));
  ChangeCounts counts;
  for (auto _ : state) {
    auto current = BuildSessionOctree(f.scans[n - 1], {});
    auto r = DetectChanges(n > 1 ? f.lifelong[n - 2].get() : nullptr, **current, {});
    counts = r->counts;
    benchmark::DoNotOptimize(r->lifelong);
  }
  state.counters["removed"] = counts.removed;
  state.counters["added"] = counts.added;
  state.counters["lifelong_voxels"] = counts.lifelong_occupied;
  state.counters["lifelong_MB"] = f.lifelong[n - 1]->memoryUsage() / 1e6;
}
BENCHMARK(BM_IncrementalMerge)->DenseRange(1, kMaxSessions)->Unit(benchmark::kMillisecond);

void BM_DetectChangesOnly(benchmark::State& state) {
  Fixture& f = Get();
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto r = DetectChanges(n > 1 ? f.lifelong[n - 2].get() : nullptr, *f.sessions[n - 1], {});
    benchmark::DoNotOptimize(r->lifelong);
  }
}
BENCHMARK(BM_DetectChangesOnly)->DenseRange(1, kMaxSessions)->Unit(benchmark::kMillisecond);

void BM_NaiveRebuild(benchmark::State& state) {
  Fixture& f = Get();
  const int n = static_cast<int>(state.range(0));
  std::vector<PlacedScan> all;
  for (int k = 0; k < n; ++k) all.insert(all.end(), f.scans[k].begin(), f.scans[k].end());
  for (auto _ : state) {
    auto tree = BuildSessionOctree(all, {});
    benchmark::DoNotOptimize(tree);
  }
  state.counters["scans"] = static_cast<double>(all.size());
}
BENCHMARK(BM_NaiveRebuild)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(12)->Unit(benchmark::kMillisecond);

void BM_ReplayAfterMove(benchmark::State& state) {
  Fixture& f = Get();
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto moved = BuildSessionOctree(f.scans[0], {});
    std::vector<const octomap::OcTree*> chain = {moved->get()};
    for (int k = 1; k < n; ++k) chain.push_back(f.sessions[k].get());
    auto r = ReplayLifelong(nullptr, chain, {});
    benchmark::DoNotOptimize(r->lifelong);
  }
}
BENCHMARK(BM_ReplayAfterMove)
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Arg(8)
    ->Arg(12)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace exomap::core::change

BENCHMARK_MAIN();
