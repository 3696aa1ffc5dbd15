// Peak memory of one merge into a map of ten sessions, lazy against eager blob loading.
// A setup process simulates eleven overlapping 320x240 sessions of the test-world lab into
// a store file, computes their features, merges the first ten and commits each version.
// Then one process per mode opens the store, rebuilds the keyframe index from the head and
// merges the eleventh session:
//   lazy      the store's default blob cache (256 MB): blobs are read when a stage needs them
//   lazy-32   the same with a 32 MB cache bound
//   eager     (the baseline) first reads and holds every blob of every keyframe of all
//             eleven sessions, as a loader without lazy loading would
// Each process reports its peak RSS (VmHWM) before and after the merge, and the parent its
// rusage maximum. Not a Google Benchmark loop: one merge per process is the measurement.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "core/merge/map_merger.h"
#include "tests/core/merge/merge_test_world.h"

namespace exomap::core::merge {
namespace {

constexpr int kSessions = 11;
constexpr char kVocabulary[] = "vocabulary";

// The process's peak resident set (VmHWM) in MiB, from /proc/self/status.
double PeakRssMiB() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      double kb = 0;
      in >> kb;
      return kb / 1024.0;
    }
    std::getline(in, key);
  }
  return -1;
}

int Setup(const std::filesystem::path& path) {
  const sim::World world = sim::testing::TestWorld();
  auto renderer = sim::Renderer::Create(world);
  auto opened = storage::SqliteStore::Open(path);
  if (!renderer.ok() || !opened.ok()) return 1;
  storage::SqliteStore& st = **opened;
  std::vector<std::string> ids;
  for (int i = 0; i < kSessions; ++i) {
    auto s = testing::SimulateAndStore(world, **renderer, testing::LabWalk(i), 100 + i,
                                       "memory " + std::to_string(i), &st);
    if (!s.ok()) return std::fprintf(stderr, "%s\n", s.status().ToString().c_str()), 1;
    ids.push_back(s->session.header.id);
    if (!ComputeKeyframeFeatures(st, ids.back(), nullptr).ok()) return 1;
  }
  recognition::VocabularyTrainingOptions vo;
  vo.k = 8;
  vo.levels = 3;
  auto vocabulary = TrainVocabularyFromSessions(st, {ids[0], ids[1]}, vo);
  if (!vocabulary.ok() || !st.PutMapBlob(kVocabulary, vocabulary->Serialize()).ok()) return 1;
  MapMerger merger;
  if (!merger.Rebuild(st, MapState{}, *vocabulary).ok()) return 1;
  MapState state;
  for (int i = 0; i < kSessions; ++i) {
    if (!ComputeKeyframeFeatures(st, ids[i], &*vocabulary).ok()) return 1;
    if (i == kSessions - 1) break;  // the measured merge
    auto r = merger.Merge(st, state, ids[i]);
    if (!r.ok() || !r->accepted || !merger.Commit(*r).ok()) return 1;
    if (!st.CommitVersion(r->state, ids[i], r->session_state, r->session_reason).ok()) return 1;
    state = r->state;
  }
  std::fprintf(stderr, "setup: %d sessions stored, %zu merged\n", kSessions,
               state.sessions.size());
  return 0;
}

// One measured merge; prints "mode peak_before peak_after seconds blob_reads".
int Measure(const std::filesystem::path& path, const std::string& mode) {
  storage::StoreOptions options;
  if (mode == "lazy-32") options.blob_cache_bytes = 32ll << 20;
  auto opened = storage::SqliteStore::Open(path, options);
  if (!opened.ok()) return 1;
  storage::SqliteStore& st = **opened;
  auto head = st.LoadHead();
  auto bytes = st.GetMapBlob(kVocabulary);
  if (!head.ok() || !bytes.ok()) return 1;
  auto vocabulary = recognition::Vocabulary::Deserialize(*bytes);
  if (!vocabulary.ok()) return 1;
  MapMerger merger;
  if (!merger.Rebuild(st, *head, *vocabulary).ok()) return 1;
  auto page = st.ListSessions(100, "");
  if (!page.ok()) return 1;
  std::string next_id;
  for (const auto& s : page->sessions) {
    if (std::find(head->sessions.begin(), head->sessions.end(), s.id) == head->sessions.end()) {
      next_id = s.id;
    }
  }
  std::vector<std::shared_ptr<const std::string>> held;  // eager: every blob, kept
  size_t held_bytes = 0;
  if (mode == "eager") {
    for (const auto& s : page->sessions) {
      auto header = st.GetSessionHeader(s.id);
      if (!header.ok()) return 1;
      for (const Vertex& v : header->vertices) {
        for (BlobKind kind : {BlobKind::kColor, BlobKind::kDepth, BlobKind::kRight,
                              BlobKind::kCloud, BlobKind::kOrbFeatures, BlobKind::kSiftFeatures,
                              BlobKind::kBowVector}) {
          auto blob = st.GetBlob(s.id, v.id, kind);
          if (blob.ok()) {
            held_bytes += (*blob)->size();
            held.push_back(*blob);
          }
        }
      }
    }
  }
  const double before = PeakRssMiB();
  const auto reads_before = st.stats().blob_reads;
  auto r = merger.Merge(st, *head, next_id);
  if (!r.ok() || !r->accepted) return 1;
  std::printf("%-8s peak RSS before merge %7.1f MiB, after %7.1f MiB; merge %.1f s, %lld blob "
              "reads, %zu blobs held (%.1f MiB)\n",
              mode.c_str(), before, PeakRssMiB(), r->diagnostics.seconds.total,
              static_cast<long long>(st.stats().blob_reads - reads_before), held.size(),
              held_bytes / 1048576.0);
  std::fflush(stdout);  // the child leaves by _exit, which does not flush
  return 0;
}

// Runs fn in a child process; returns its exit code and its maximum RSS (MiB) in *max_rss.
template <typename Fn>
int InChild(Fn fn, double* max_rss) {
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) _exit(fn());
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) != pid) return -1;
  *max_rss = usage.ru_maxrss / 1024.0;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace
}  // namespace exomap::core::merge

int main() {
  using namespace exomap::core::merge;
  auto store = testing::OpenTempStore("memory");  // a fresh path, removed at exit
  if (!store.ok()) return 1;
  const std::filesystem::path path = (*store)->path;
  (*store)->store.reset();
  double rss = 0;
  if (InChild([&] { return Setup(path); }, &rss) != 0) {
    std::fprintf(stderr, "setup failed\n");
    return 1;
  }
  std::printf("setup process: max RSS %.1f MiB\n", rss);
  for (const char* mode : {"eager", "lazy", "lazy-32"}) {
    if (InChild([&] { return Measure(path, mode); }, &rss) != 0) {
      std::fprintf(stderr, "%s failed\n", mode);
      return 1;
    }
    std::printf("%-8s process max RSS %.1f MiB\n", mode, rss);
  }
  return 0;
}
