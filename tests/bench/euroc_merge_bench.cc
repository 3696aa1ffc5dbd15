// Table I on the simulator's `euroc` scenario, in process: the six sessions of a scenario
// run (`exomap-sim scenario euroc --out DIR --seed 1`, DIR in EXOMAP_EUROC_SCENARIO) are
// stored, given features and a vocabulary trained on the first (k10 L4, as the daemon
// does), merged in order, and every vertex compared with the ground truth after one SE(3)
// alignment of the whole map (as the paper evaluates). Arg 0 is the baseline in the same
// run: the merge without intra-session loops and without the edge-consistency filter
// (the configuration of the earlier Table I); arg 1 the defaults.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "client/bundle/bundle.h"
#include "core/eval/trajectory_metrics.h"
#include "core/merge/map_merger.h"
#include "tests/core/merge/merge_test_world.h"
#include "sim/trajectory.h"

namespace exomap::core::merge {
namespace {

namespace fs = std::filesystem;

struct Sequence {
  std::string name, id;
  std::vector<Vertex> vertices;
  std::vector<Eigen::Vector3d> truth;  // at each vertex's time (nearest ground-truth pose)
};

struct Fixture {
  std::unique_ptr<testing::TempStore> store;
  std::vector<Sequence> sequences;
  recognition::Vocabulary vocabulary;
  std::string error;
};

fs::path ScenarioDir() {
  const char* dir = std::getenv("EXOMAP_EUROC_SCENARIO");
  return dir ? fs::path(dir) : fs::path("/tmp/euroc_run/scn");
}

StatusOr<std::vector<Eigen::Vector3d>> TruthAt(const fs::path& bundle,
                                               const std::vector<Vertex>& vertices) {
  auto gt = core::ReadTum(bundle / "ground_truth" / "poses.txt");
  if (!gt.ok()) return gt.status();
  std::vector<Eigen::Vector3d> out;
  for (const Vertex& v : vertices) {
    const sim::StampedPose* best = nullptr;
    for (const sim::StampedPose& p : *gt) {
      if (!best || std::abs(p.t - v.timestamp) < std::abs(best->t - v.timestamp)) best = &p;
    }
    if (!best || std::abs(best->t - v.timestamp) > 0.02) {
      return NotFound("no ground truth within 20 ms of a vertex of " + bundle.string());
    }
    out.push_back(best->pose.translation);
  }
  return out;
}

Fixture* Build() {
  auto* f = new Fixture();
  const std::vector<std::string> names = {"V1_01", "V1_02", "V1_03", "V2_01", "V2_02", "V2_03"};
  auto store = testing::OpenTempStore("euroc");
  if (!store.ok()) return f->error = store.status().ToString(), f;
  f->store = std::move(*store);
  SessionStore& st = *f->store->store;
  for (const std::string& name : names) {
    const fs::path dir = ScenarioDir() / name;
    auto session = client::ReadBundle(dir);
    if (!session.ok()) return f->error = dir.string() + ": " + session.status().ToString(), f;
    Sequence s;
    s.name = name;
    s.id = session->header.id;
    s.vertices = session->header.vertices;
    auto truth = TruthAt(dir, s.vertices);
    if (!truth.ok()) return f->error = truth.status().ToString(), f;
    s.truth = std::move(*truth);
    if (auto put = st.PutSession(*session, "digest-" + name); !put.ok()) {
      return f->error = put.status().ToString(), f;
    }
    auto features = ComputeKeyframeFeatures(st, s.id, nullptr);
    if (!features.ok()) return f->error = features.status().ToString(), f;
    std::fprintf(stderr, "%s: %zu keyframes, features %.1f s\n", name.c_str(), s.vertices.size(),
                 features->seconds);
    f->sequences.push_back(std::move(s));
  }
  auto vocabulary = TrainVocabularyFromSessions(st, {f->sequences[0].id}, {});
  if (!vocabulary.ok()) return f->error = vocabulary.status().ToString(), f;
  f->vocabulary = std::move(*vocabulary);
  for (const Sequence& s : f->sequences) {
    auto bow = ComputeKeyframeFeatures(st, s.id, &f->vocabulary);
    if (!bow.ok()) return f->error = bow.status().ToString(), f;
  }
  return f;
}

Fixture& Get() {
  static Fixture* f = Build();
  return *f;
}

void BM_EurocTableI(benchmark::State& state) {
  Fixture& f = Get();
  if (!f.error.empty()) {
    state.SkipWithError(("fixture: " + f.error + " (set EXOMAP_EUROC_SCENARIO)").c_str());
    return;
  }
  MergeOptions options;
  if (state.range(0) == 0) {
    options.loops.enabled = false;
    options.consistency.enabled = false;
  }
  SessionStore& st = *f.store->store;
  for (auto _ : state) {
    MapMerger merger;
    if (!merger.Rebuild(st, MapState{}, f.vocabulary).ok()) {
      state.SkipWithError("rebuild failed");
      return;
    }
    MapState map;
    double seconds = 0;
    for (const Sequence& s : f.sequences) {
      auto r = merger.Merge(st, map, s.id, options);
      if (!r.ok() || !r->accepted || !merger.Commit(*r).ok()) {
        state.SkipWithError((s.name + ": " + (r.ok() ? r->reason : r.status().ToString())).c_str());
        return;
      }
      const MergeDiagnostics& d = r->diagnostics;
      std::fprintf(stderr,
                   "  arg %lld %s: %s, %d inter-session edges (%d dropped), %d loop edges "
                   "(%d refused by odometry), %.1f s\n",
                   static_cast<long long>(state.range(0)), s.name.c_str(),
                   SessionStateName(r->session_state), d.edges_added, d.edges_inconsistent,
                   d.loop_edges_added, d.loops_inconsistent, d.seconds.total);
      seconds += d.seconds.total;
      map = r->state;
    }
    std::vector<Eigen::Vector3d> est, gt;
    for (const Sequence& s : f.sequences) {
      for (size_t i = 0; i < s.vertices.size(); ++i) {
        est.push_back(map.poses.at({s.id, s.vertices[i].id}).translation);
        gt.push_back(s.truth[i]);
      }
    }
    auto alignment = AlignPoints(est, gt, false);
    if (!alignment.ok()) {
      state.SkipWithError(alignment.status().ToString().c_str());
      return;
    }
    size_t k = 0;
    double total = 0;
    for (const Sequence& s : f.sequences) {
      double sum = 0;
      for (size_t i = 0; i < s.vertices.size(); ++i, ++k) {
        sum += (alignment->T_gt_est * est[k] - gt[k]).squaredNorm();
      }
      total += sum;
      state.counters[s.name] = std::sqrt(sum / s.vertices.size());
    }
    state.counters["all"] = std::sqrt(total / est.size());
    state.counters["merge_s"] = seconds;
  }
}
BENCHMARK(BM_EurocTableI)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace exomap::core::merge

BENCHMARK_MAIN();
