// Place-recognition benchmarks: BoW query latency (p50/p99) and database bytes at 10,000
// keyframes for a ~10k-word and a ~50k-word vocabulary, against brute-force L1 scoring of
// every keyframe in the same run; add/remove cost; BoW transform; vocabulary loading.
//
// Keyframes are made from real ORB descriptors (the 96 EuRoC V1_01_start images, the loop
// pairs and the 10 TUM images of the real-data folder, EXOMAP_DATA_DIR, see
// docs/benchmarks.md; synthetic textured images without them): each keyframe mixes two
// real images' descriptors with a few bits flipped per descriptor, so word frequencies
// follow real images. Run:  build/bench/recognition_bench

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "core/recognition/dbow2_yaml.h"
#include "core/recognition/keyframe_database.h"
#include "core/recognition/orb_features.h"
#include "core/recognition/vocabulary_training.h"
#include "tests/core/recognition/recognition_test_util.h"

namespace exomap::core::recognition {
namespace {

namespace fs = std::filesystem;
constexpr int kKeyframes = 10000;
constexpr int kKeyframesPerSession = 500;
constexpr int kQueries = 300;
constexpr int kTopK = 10;

// ORB descriptors of the real (or synthetic) base images.
const std::vector<cv::Mat>& BaseDescriptors() {
  static const std::vector<cv::Mat> base = [] {
    std::vector<cv::Mat> out;
    const fs::path data = testing::DataDir();
    std::vector<fs::path> files;
    for (const char* cam : {"cam0", "cam1"}) {
      const fs::path dir = data / "euroc_images" / "V1_01_start" / cam / "data";
      if (fs::exists(dir)) {
        for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
      }
    }
    for (const char* dir : {"euroc_images/loop_pairs", "tum_images"}) {
      if (!fs::exists(data / dir)) continue;
      for (const auto& e : fs::directory_iterator(data / dir)) {
        if (e.path().extension() == ".png") files.push_back(e.path());
      }
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      const cv::Mat img = cv::imread(f.string(), cv::IMREAD_GRAYSCALE);
      if (!img.empty()) out.push_back(ExtractOrb(img)->descriptors);
    }
    for (uint64_t s = 0; out.size() < 100; ++s) {  // no real data: synthetic images
      out.push_back(ExtractOrb(testing::TexturedImage(1000 + s))->descriptors);
    }
    return out;
  }();
  return base;
}

// A descriptor set mixing 60 % of image a with 40 % of image b, each descriptor with
// about `flips` random bits flipped: another view of a similar place.
cv::Mat SyntheticView(std::mt19937_64* rng, int flips) {
  const auto& base = BaseDescriptors();
  const cv::Mat& a = base[(*rng)() % base.size()];
  const cv::Mat& b = base[(*rng)() % base.size()];
  cv::Mat out(0, 32, CV_8U);
  std::uniform_real_distribution<double> u(0, 1);
  for (const auto& [m, keep] : {std::pair{&a, 0.6}, std::pair{&b, 0.4}}) {
    for (int r = 0; r < m->rows; ++r) {
      if (u(*rng) > keep) continue;
      cv::Mat row = m->row(r).clone();
      for (int f = 0; f < flips; ++f) {
        const uint64_t bit = (*rng)() % 256;
        row.at<uint8_t>(0, static_cast<int>(bit / 8)) ^= static_cast<uint8_t>(1u << (bit % 8));
      }
      out.push_back(row);
    }
  }
  return out;
}

// One benchmark world: a vocabulary, 10,000 keyframes in both databases, queries.
struct World {
  Vocabulary voc;
  double train_seconds = 0;
  std::unique_ptr<KeyframeDatabase> db;
  std::vector<BowVector> keyframes;  // the brute-force baseline's storage
  std::vector<BowVector> queries;
  cv::Mat one_view;  // ~1000 descriptors for the transform benchmark
};

World BuildWorld(int k, int levels, int jittered_copies) {
  World w;
  std::vector<cv::Mat> training = BaseDescriptors();
  std::mt19937_64 rng(42);
  for (int c = 0; c < jittered_copies; ++c) {  // more training data for the bigger tree
    for (size_t i = 0; i < BaseDescriptors().size(); ++i)
      training.push_back(SyntheticView(&rng, 12));
  }
  VocabularyTrainingOptions options;
  options.k = k;
  options.levels = levels;
  StatusOr<VocabularyTrainingResult> trained = TrainVocabulary(training, options);
  if (!trained.ok()) std::abort();  // a benchmark set-up bug, not user input
  w.voc = std::move(trained->vocabulary);
  w.train_seconds = trained->seconds;
  w.db = std::make_unique<KeyframeDatabase>(w.voc.num_words());
  for (int i = 0; i < kKeyframes; ++i) {
    w.keyframes.push_back(*w.voc.Transform(SyntheticView(&rng, 8)));
    (void)w.db->Add(i / kKeyframesPerSession, i, i * 0.5, w.keyframes.back());
  }
  for (int q = 0; q < kQueries; ++q) w.queries.push_back(*w.voc.Transform(SyntheticView(&rng, 8)));
  w.one_view = BaseDescriptors()[0];
  return w;
}

World& GetWorld(int which) {
  static World small = BuildWorld(10, 4, 0);  // ~10k words
  if (which == 0) return small;
  static World large = BuildWorld(15, 4, 2);  // up to 50,625 words
  return large;
}

size_t ForwardBytes(const std::vector<BowVector>& keyframes) {
  size_t bytes = keyframes.capacity() * sizeof(BowVector);
  for (const BowVector& v : keyframes) bytes += v.capacity() * sizeof(BowEntry);
  return bytes;
}

// Wall and thread-CPU time of one call, in milliseconds (the CI machine is shared, so the
// CPU time is the figure that does not depend on the neighbours' load).
struct Timer {
  Timer() : wall(std::chrono::steady_clock::now()), cpu(ThreadCpuMs()) {}
  static double ThreadCpuMs() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
  }
  void Stop(std::vector<double>* wall_ms, std::vector<double>* cpu_ms) const {
    wall_ms->push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall).count());
    cpu_ms->push_back(ThreadCpuMs() - cpu);
  }
  std::chrono::steady_clock::time_point wall;
  double cpu;
};

void SetPercentiles(benchmark::State& state, std::vector<double> wall, std::vector<double> cpu) {
  if (wall.empty()) return;
  for (auto* v : {&wall, &cpu}) std::sort(v->begin(), v->end());
  const size_t p99 = std::min(wall.size() - 1, wall.size() * 99 / 100);
  state.counters["p50_ms"] = wall[wall.size() / 2];
  state.counters["p99_ms"] = wall[p99];
  state.counters["p50_cpu_ms"] = cpu[cpu.size() / 2];
  state.counters["p99_cpu_ms"] = cpu[p99];
}

void AddWorldCounters(benchmark::State& state, const World& w) {
  state.counters["words"] = w.voc.num_words();
  state.counters["keyframes"] = static_cast<double>(w.db->size());
  double words_per_kf = 0;
  for (const BowVector& v : w.keyframes) words_per_kf += v.size();
  state.counters["words_per_kf"] = words_per_kf / w.keyframes.size();
}

// Inverted-index query over all 10,000 keyframes (a new session against all earlier ones).
void BM_InvertedIndexQuery(benchmark::State& state) {
  World& w = GetWorld(static_cast<int>(state.range(0)));
  const QueryFilter filter = QueryFilter::InterSession(kKeyframes / kKeyframesPerSession, true);
  std::vector<double> wall, cpu;
  double visited = 0;
  size_t q = 0;
  for (auto _ : state) {
    const Timer timer;
    QueryStats stats;
    auto r = w.db->Query(w.queries[q++ % w.queries.size()], kTopK, filter, &stats);
    benchmark::DoNotOptimize(r);
    timer.Stop(&wall, &cpu);
    visited += static_cast<double>(stats.entries_visited);
  }
  state.counters["visited_per_query"] = visited / static_cast<double>(state.iterations());
  SetPercentiles(state, wall, cpu);
  AddWorldCounters(state, w);
  state.counters["db_MB"] = w.db->MemoryBytes() / 1e6;
  state.counters["entries"] = static_cast<double>(w.db->num_entries());
}
BENCHMARK(BM_InvertedIndexQuery)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kQueries);

// Naive baseline: L1Score of the query against every stored keyframe vector, top-k.
void BM_BruteForceQuery(benchmark::State& state) {
  World& w = GetWorld(static_cast<int>(state.range(0)));
  std::vector<double> wall, cpu;
  size_t q = 0;
  for (auto _ : state) {
    const Timer timer;
    const BowVector& query = w.queries[q++ % w.queries.size()];
    std::vector<std::pair<double, int>> scored;
    scored.reserve(w.keyframes.size());
    for (size_t i = 0; i < w.keyframes.size(); ++i) {
      scored.push_back({L1Score(query, w.keyframes[i]), static_cast<int>(i)});
    }
    std::partial_sort(scored.begin(), scored.begin() + kTopK, scored.end(), std::greater<>());
    benchmark::DoNotOptimize(scored);
    timer.Stop(&wall, &cpu);
  }
  SetPercentiles(state, wall, cpu);
  AddWorldCounters(state, w);
  state.counters["db_MB"] = ForwardBytes(w.keyframes) / 1e6;
}
BENCHMARK(BM_BruteForceQuery)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(50);

// Building the 10,000-keyframe database from BoW vectors (time per Add in the counter).
void BM_AddAll(benchmark::State& state) {
  World& w = GetWorld(static_cast<int>(state.range(0)));
  std::vector<double> wall, cpu;
  for (auto _ : state) {
    const Timer timer;
    KeyframeDatabase db(w.voc.num_words());
    for (int i = 0; i < kKeyframes; ++i)
      (void)db.Add(i / kKeyframesPerSession, i, i, w.keyframes[i]);
    benchmark::DoNotOptimize(db);
    timer.Stop(&wall, &cpu);
    state.counters["db_MB"] = db.MemoryBytes() / 1e6;
  }
  state.counters["us_per_add_cpu"] = cpu[cpu.size() / 2] * 1e3 / kKeyframes;
}
BENCHMARK(BM_AddAll)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

// Removing one keyframe and adding it back (lazy tombstones; compaction amortised).
void BM_RemoveOneAndReAdd(benchmark::State& state) {
  World& w = GetWorld(static_cast<int>(state.range(0)));
  std::mt19937_64 rng(5);
  for (auto _ : state) {
    const int i = static_cast<int>(rng() % kKeyframes);
    (void)w.db->Remove(i / kKeyframesPerSession, i);
    (void)w.db->Add(i / kKeyframesPerSession, i, i * 0.5, w.keyframes[i]);
  }
  state.counters["db_MB_after"] = w.db->MemoryBytes() / 1e6;
}
BENCHMARK(BM_RemoveOneAndReAdd)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->Iterations(3000);

// Rolling back a whole 500-keyframe session (RemoveSession), then re-indexing it untimed.
void BM_RemoveSession(benchmark::State& state) {
  World& w = GetWorld(static_cast<int>(state.range(0)));
  uint32_t s = 0;
  for (auto _ : state) {
    const size_t removed = w.db->RemoveSession(s);
    benchmark::DoNotOptimize(removed);
    state.PauseTiming();
    for (int i = s * kKeyframesPerSession; i < static_cast<int>(s + 1) * kKeyframesPerSession;
         ++i) {
      (void)w.db->Add(s, i, i * 0.5, w.keyframes[i]);
    }
    s = (s + 1) % (kKeyframes / kKeyframesPerSession);
    state.ResumeTiming();
  }
}
BENCHMARK(BM_RemoveSession)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(20);

// Turning one real image's ~1000 ORB descriptors into a BoW vector.
void BM_Transform(benchmark::State& state) {
  World& w = GetWorld(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(w.voc.Transform(w.one_view));
  state.counters["descriptors"] = w.one_view.rows;
  state.counters["train_s"] = w.train_seconds;
}
BENCHMARK(BM_Transform)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// A full k = 10, L = 6 tree (1,000,000 words, random centres) in our own format.
const std::string& MillionWordBlob() {
  static const std::string blob = [] {
    VocabularyTree t;
    t.k = 10;
    t.levels = 6;
    std::mt19937_64 rng(9);
    t.parent.push_back(0);
    t.descriptor.push_back({});
    t.word_id.push_back(-1);
    t.weight.push_back(0);
    size_t level_begin = 0, level_end = 1;
    int32_t word = 0;
    for (int level = 0; level < 6; ++level) {
      for (size_t p = level_begin; p < level_end; ++p) {
        for (int c = 0; c < 10; ++c) {
          t.parent.push_back(static_cast<uint32_t>(p));
          t.descriptor.push_back({rng(), rng(), rng(), rng()});
          t.word_id.push_back(level == 5 ? word++ : -1);
          t.weight.push_back(1.0);
        }
      }
      level_begin = level_end;
      level_end = t.parent.size();
    }
    return Vocabulary::FromTree(t)->Serialize();
  }();
  return blob;
}

void BM_LoadMillionWordVocabulary(benchmark::State& state) {
  const std::string& blob = MillionWordBlob();
  for (auto _ : state) {
    StatusOr<Vocabulary> v = Vocabulary::Deserialize(blob);
    if (!v.ok() || v->num_words() != 1000000) state.SkipWithError("bad vocabulary");
    benchmark::DoNotOptimize(v);
  }
  state.counters["blob_MB"] = blob.size() / 1e6;
}
BENCHMARK(BM_LoadMillionWordVocabulary)->Unit(benchmark::kMillisecond);

// Linear DBoW2 YAML parse of the real files (DBoW2's own loader is quadratic).
void BM_LoadDbow2Yaml(benchmark::State& state) {
  const char* name =
      state.range(0) == 0 ? "kimera_small_voc_k9L3.yml.gz" : "slambook_orb_k10L5_tum10img.yml.gz";
  const fs::path path = testing::DataDir() / "vocabulary" / name;
  if (!fs::exists(path)) {
    state.SkipWithError(("real data missing: " + path.string()).c_str());
    return;
  }
  for (auto _ : state) {
    StatusOr<Dbow2YamlResult> r = LoadDbow2YamlVocabulary(path.string());
    if (!r.ok()) state.SkipWithError(r.status().ToString().c_str());
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_LoadDbow2Yaml)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace exomap::core::recognition

BENCHMARK_MAIN();
