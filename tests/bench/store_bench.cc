// SQLite store: upload throughput and GetBlob latency, cached against uncached, for real
// 640x480 RGB-D keyframes (rgbd_frames/kinect5 in the real-data folder, EXOMAP_DATA_DIR, see
// docs/benchmarks.md; synthetic bytes of the same sizes when the data is absent). The database lives in the build tree, on a real disk, so
// that synchronous=FULL pays its fsync.
//
//   build-x/bench/store_bench --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "storage/session_digest.h"
#include "storage/sqlite_store.h"
#include "tests/missing_data.h"

namespace exomap::storage {
namespace {

namespace fs = std::filesystem;

constexpr int kKeyframesPerSession = 10;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Five real keyframes: colour PNG as recorded, depth re-encoded as 16-bit PNG, and a cloud
// back-projected from every 4th depth pixel (up to 19,200 points).
std::vector<core::Keyframe> LoadKeyframes() {
  const fs::path dir = exomap::testing::RealData() / "rgbd_frames/kinect5";
  std::vector<core::Keyframe> frames;
  for (int i = 1; i <= 5; ++i) {
    core::Keyframe k;
    k.color_png = ReadFile(dir / "color" / (std::to_string(i) + ".png"));
    cv::Mat depth =
        cv::imread((dir / "depth" / (std::to_string(i) + ".pgm")).string(), cv::IMREAD_ANYDEPTH);
    if (k.color_png.empty() || depth.empty() || depth.type() != CV_16U) break;
    std::vector<uchar> png;
    cv::imencode(".png", depth, png);
    k.depth_png.assign(png.begin(), png.end());
    for (int v = 0; v < depth.rows; v += 4) {
      for (int u = 0; u < depth.cols; u += 4) {
        const float z = depth.at<uint16_t>(v, u) / 1000.0f;
        if (z > 0) k.cloud.emplace_back((u - 325.5f) * z / 518.0f, (v - 253.5f) * z / 519.0f, z);
      }
    }
    frames.push_back(std::move(k));
  }
  if (frames.empty()) {  // no real data: random bytes of typical sizes
    std::mt19937 rng(1);
    auto bytes = [&](size_t n) {
      std::string s(n, '\0');
      for (char& c : s) c = static_cast<char>(rng());
      return s;
    };
    for (int i = 0; i < 5; ++i) {
      core::Keyframe k;
      k.color_png = bytes(430000);
      k.depth_png = bytes(250000);
      for (int p = 0; p < 19200; ++p) k.cloud.emplace_back(p * 1e-3f, 1.0f, 2.0f + (p % 7) * 0.01f);
      frames.push_back(std::move(k));
    }
  }
  return frames;
}

const std::vector<core::Keyframe>& Keyframes() {
  static const std::vector<core::Keyframe> frames = LoadKeyframes();
  return frames;
}

core::Session MakeSession(int n) {
  core::Session s;
  char id[40];
  std::snprintf(id, sizeof(id), "00000000-0000-4000-8000-%012d", n);
  s.header.id = id;
  s.header.camera = {640, 480, 518, 519, 325.5, 253.5, 1000, {}, 0};
  for (int i = 0; i < kKeyframesPerSession; ++i) {
    core::Vertex v;
    v.id = i;
    v.timestamp = i;
    s.header.vertices.push_back(v);
    if (i > 0) s.header.edges.push_back({i - 1, i, {}, core::Matrix6d::Identity(), {}});
    core::Keyframe k = Keyframes()[i % Keyframes().size()];
    k.vertex_id = i;
    s.keyframes.push_back(std::move(k));
  }
  return s;
}

int64_t RawBytes(const core::Session& s) {
  int64_t n = 0;
  for (const auto& k : s.keyframes)
    n += k.color_png.size() + k.depth_png.size() + 12 * k.cloud.size();
  return n;
}

fs::path FreshDbPath(const std::string& name) {
  const fs::path path = fs::path(EXOMAP_BINARY_DIR) / ("store_bench_" + name + ".db");
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path.string() + suffix);
  return path;
}

std::unique_ptr<SqliteStore> OpenStore(const fs::path& path, int64_t cache_bytes) {
  StoreOptions options;
  options.blob_cache_bytes = cache_bytes;
  auto store = SqliteStore::Open(path, options);
  if (!store.ok()) return nullptr;
  return std::move(store).value();
}

// One whole upload per iteration: digest, compression, one transaction, fsync.
void BM_PutSession(benchmark::State& state) {
  auto store = OpenStore(FreshDbPath("put"), 0);
  if (store == nullptr) return state.SkipWithError("cannot open the store");
  core::Session s = MakeSession(0);
  int n = 0;
  for (auto _ : state) {
    char id[40];
    std::snprintf(id, sizeof(id), "00000000-0000-4000-8000-%012d", ++n);
    s.header.id = id;
    auto put = store->PutSession(s, SessionDigest(s));
    if (!put.ok()) return state.SkipWithError(put.status().ToString().c_str());
  }
  state.SetBytesProcessed(state.iterations() * RawBytes(s));
  state.counters["keyframes/s"] =
      benchmark::Counter(state.iterations() * kKeyframesPerSession, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PutSession)->Unit(benchmark::kMillisecond)->UseRealTime();

// GetBlob of one keyframe's blob kind; arg 0 = cache off (every read hits SQLite, then
// decompression and SHA-256), arg 1 = cache on (warm).
void BM_GetBlob(benchmark::State& state, core::BlobKind kind) {
  const bool cached = state.range(0) == 1;
  // One ten-keyframe session, written once per process and read by every run.
  static const fs::path path = [] {
    const fs::path p = FreshDbPath("read");
    auto writer = OpenStore(p, 0);
    core::Session s = MakeSession(1);
    if (writer == nullptr || !writer->PutSession(s, SessionDigest(s)).ok()) return fs::path();
    return p;
  }();
  if (path.empty()) return state.SkipWithError("cannot write the session to read");
  auto store = OpenStore(path, cached ? (256ll << 20) : 0);
  if (store == nullptr) return state.SkipWithError("cannot open the store");
  const std::string id = MakeSession(1).header.id;
  int64_t bytes = 0;
  int v = 0;
  for (auto _ : state) {
    auto blob = store->GetBlob(id, v, kind);
    if (!blob.ok()) return state.SkipWithError(blob.status().ToString().c_str());
    bytes += (*blob)->size();
    benchmark::DoNotOptimize(blob);
    if (!cached) v = (v + 1) % kKeyframesPerSession;
  }
  state.SetBytesProcessed(bytes);
  state.counters["blob_reads"] = static_cast<double>(store->stats().blob_reads);
  state.counters["cache_hits"] = static_cast<double>(store->stats().cache_hits);
}
BENCHMARK_CAPTURE(BM_GetBlob, color, core::BlobKind::kColor)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_GetBlob, depth, core::BlobKind::kDepth)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_GetBlob, cloud, core::BlobKind::kCloud)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace exomap::storage

BENCHMARK_MAIN();
