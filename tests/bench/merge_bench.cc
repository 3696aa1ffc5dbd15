// Merge time per session against the number of sessions already in the map (1 to 20), split
// by stage: recognition (BoW queries against the map), registration (blob loading, SIFT
// matching, PnP), intra-session loops (their queries and registration) and optimisation.
// Sessions are simulated 320x240 walks through the simulator's test-world lab, all
// overlapping (testing::LabWalk). BM_MergeSession/n merges the n-th session into the map of
// the first n - 1 and commits it, so the arguments must run in increasing order (they do).
// Baseline in the same run: the merge into a map of one session (n = 2); the ratios say
// whether a stage grows with history. BM_Merge100Keyframes merges one 640x480 session of
// about 100 keyframes into a map of five.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "core/merge/map_merger.h"
#include "tests/core/merge/merge_test_world.h"

namespace exomap::core::merge {
namespace {

constexpr int kMaxSessions = 20;

struct Fixture {
  sim::World world = sim::testing::TestWorld();
  std::unique_ptr<sim::Renderer> renderer;
  std::unique_ptr<testing::TempStore> store;
  std::vector<std::string> ids;
  recognition::Vocabulary vocabulary;
  MapMerger merger;
  std::vector<MapState> states{MapState{}};  // states[k]: the map of the first k sessions
  double baseline_total = 0;                 // seconds of the merge into a map of one
  bool ok = false;
};

Fixture* Build() {
  auto* f = new Fixture();
  auto renderer = sim::Renderer::Create(f->world);
  auto store = testing::OpenTempStore("bench");
  if (!renderer.ok() || !store.ok()) return f;
  f->renderer = std::move(*renderer);
  f->store = std::move(*store);
  SessionStore& st = *f->store->store;
  for (int i = 0; i < kMaxSessions; ++i) {
    auto s = testing::SimulateAndStore(f->world, *f->renderer, testing::LabWalk(i), 100 + i,
                                       "bench " + std::to_string(i), &st);
    if (!s.ok()) {
      std::fprintf(stderr, "simulation: %s\n", s.status().ToString().c_str());
      return f;
    }
    f->ids.push_back(s->session.header.id);
    auto features = ComputeKeyframeFeatures(st, f->ids.back(), nullptr);
    if (!features.ok()) return f;
    std::fprintf(stderr, "session %d: %d keyframes, ORB + SIFT extraction %.2f s (at upload)\n",
                 i + 1, features->keyframes, features->seconds);
  }
  recognition::VocabularyTrainingOptions vo;
  vo.k = 8;
  vo.levels = 3;
  auto vocabulary = TrainVocabularyFromSessions(st, {f->ids[0], f->ids[1]}, vo);
  if (!vocabulary.ok()) return f;
  f->vocabulary = std::move(*vocabulary);
  for (const auto& id : f->ids) {
    if (!ComputeKeyframeFeatures(st, id, &f->vocabulary).ok()) return f;
  }
  f->ok = f->merger.Rebuild(st, MapState{}, f->vocabulary).ok();
  return f;
}

Fixture& Get() {
  static Fixture* f = Build();
  return *f;
}

// Merges session k (1-based) into states[k - 1] and commits it; false on any failure.
bool MergeNext(Fixture& f, MergeResult* out) {
  const int next = static_cast<int>(f.states.size()) - 1;
  auto r = f.merger.Merge(*f.store->store, f.states.back(), f.ids[next]);
  if (!r.ok() || !r->accepted || !f.merger.Commit(*r).ok()) return false;
  f.states.push_back(r->state);
  if (out) *out = std::move(*r);
  return true;
}

void ReportStages(benchmark::State& state, const MergeDiagnostics& d) {
  state.counters["keyframes"] = d.keyframes;
  state.counters["map_vertices"] = d.pose_graph.num_vertices;
  state.counters["edges"] = d.edges_added;
  state.counters["loops"] = d.loop_edges_added;
  state.counters["recognition_s"] = d.seconds.recognition;
  state.counters["registration_s"] = d.seconds.registration;
  state.counters["loops_s"] = d.seconds.loop_recognition + d.seconds.loop_registration;
  state.counters["optimisation_s"] = d.seconds.pose_graph;
  state.counters["total_s"] = d.seconds.total;
}

void BM_MergeSession(benchmark::State& state) {
  Fixture& f = Get();
  const int n = static_cast<int>(state.range(0));
  while (f.ok && static_cast<int>(f.states.size()) < n) f.ok = MergeNext(f, nullptr);
  if (!f.ok || static_cast<int>(f.states.size()) != n) {
    state.SkipWithError("fixture failed (simulation, features or an earlier merge)");
    return;
  }
  MergeResult r;
  for (auto _ : state) {
    if (!MergeNext(f, &r)) {
      state.SkipWithError("the merge failed or was refused");
      return;
    }
  }
  const MergeDiagnostics& d = r.diagnostics;
  if (n == 2) f.baseline_total = d.seconds.total;
  ReportStages(state, d);
  state.counters["state"] = static_cast<int>(r.session_state);
  if (f.baseline_total > 0) state.counters["x_baseline"] = d.seconds.total / f.baseline_total;
}
BENCHMARK(BM_MergeSession)->DenseRange(1, kMaxSessions)->Iterations(1)->Unit(benchmark::kSecond);

// One ~100-keyframe 640x480 session (three laps of the lab) into the map of the first five.
void BM_Merge100Keyframes(benchmark::State& state) {
  Fixture& f = Get();
  while (f.ok && f.states.size() < 6) f.ok = MergeNext(f, nullptr);
  if (!f.ok) {
    state.SkipWithError("fixture failed");
    return;
  }
  SessionStore& st = *f.store->store;
  static std::string id;
  if (id.empty()) {
    std::vector<Eigen::Vector2d> laps;
    for (int lap = 0; lap < 3; ++lap) {
      for (const Eigen::Vector2d& p : std::vector<Eigen::Vector2d>{
               {1.0, 1.0}, {3.6, 1.8}, {5.3, 2.0}, {5.0, 4.2}, {1.5, 4.2}, {1.0, 2.0}}) {
        laps.push_back(p);
      }
    }
    auto s = testing::SimulateAndStore(f.world, *f.renderer, laps, 900, "bench long", &st, {},
                                       640, 480);
    if (!s.ok()) {
      state.SkipWithError(s.status().ToString().c_str());
      return;
    }
    auto features = ComputeKeyframeFeatures(st, s->session.header.id, &f.vocabulary);
    if (!features.ok()) {
      state.SkipWithError(features.status().ToString().c_str());
      return;
    }
    std::fprintf(stderr, "long session: %d keyframes at 640x480, features %.1f s (at upload)\n",
                 features->keyframes, features->seconds);
    id = s->session.header.id;
  }
  MapMerger merger;  // indexes the first five sessions whatever BM_MergeSession did
  if (!merger.Rebuild(st, f.states[5], f.vocabulary).ok()) {
    state.SkipWithError("rebuild failed");
    return;
  }
  MergeDiagnostics d;
  for (auto _ : state) {
    auto r = merger.Merge(st, f.states[5], id);
    if (!r.ok() || !r->accepted) {
      state.SkipWithError("the merge failed or was refused");
      return;
    }
    d = r->diagnostics;
  }
  ReportStages(state, d);
}
BENCHMARK(BM_Merge100Keyframes)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace exomap::core::merge

BENCHMARK_MAIN();
