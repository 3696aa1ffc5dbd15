// How fast a bag is read and imported (docs/benchmarks.md, "Bundle import"). The bag is
// named by EXOMAP_BENCH_BAG (e.g. one written by `node tests/import/fixtures/make_bags.mjs
// DATA OUT --bench 10000`); without it the benchmarks skip.

#include <benchmark/benchmark.h>

#include <cstdlib>

#include "import/bag_reader.h"
#include "import/importers.h"

namespace {

const char* BagPath() { return std::getenv("EXOMAP_BENCH_BAG"); }

// Streams every message: the raw read speed the importer is compared with.
void BM_ReadAllMessages(benchmark::State& state) {
  if (!BagPath()) return state.SkipWithError("set EXOMAP_BENCH_BAG to a bag");
  for (auto _ : state) {
    auto bag = exomap::import::OpenBag(BagPath());
    if (!bag.ok()) return state.SkipWithError(bag.status().ToString().c_str());
    int64_t bytes = 0, messages = 0;
    auto s = (*bag)->Read({}, [&](const exomap::import::BagMessage& m) {
      bytes += static_cast<int64_t>(m.data.size());
      ++messages;
      return exomap::core::Status::Ok();
    });
    if (!s.ok()) return state.SkipWithError(s.ToString().c_str());
    state.counters["messages"] = double(messages);
    state.counters["MB"] = double(bytes) / 1e6;
    state.SetBytesProcessed(bytes);
  }
}
BENCHMARK(BM_ReadAllMessages)->Unit(benchmark::kSecond)->Iterations(1);

// The whole import (both passes, SGBM and PNG encoding of the keyframes), /tf poses.
void BM_ImportRosbag2(benchmark::State& state) {
  if (!BagPath()) return state.SkipWithError("set EXOMAP_BENCH_BAG to a bag");
  exomap::import::Rosbag2Options t;
  t.odom_frame = "world";
  t.base_frame = "body";
  exomap::import::ImportOptions o;
  o.gravity.align = true;
  for (auto _ : state) {
    auto session = exomap::import::ImportRosbag2(BagPath(), t, o);
    if (!session.ok()) return state.SkipWithError(session.status().ToString().c_str());
    state.counters["keyframes"] = double(session->keyframes.size());
  }
}
BENCHMARK(BM_ImportRosbag2)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
