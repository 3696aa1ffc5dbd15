// localize_bench: how often, how well and how fast exomapd finds held-out keyframes in its
// map (MapService.Localize and TrackSession), through a real daemon and real gRPC clients.
//
// The map must hold the sessions of the --map scenario folders (exomap-sim output, uploaded
// and merged); --queries are walks of the same building that were never uploaded, --outside
// walks of another building. Truth in the map frame comes from the simulator's ground truth
// relative to the nearest merged map vertex (tests/integration/map_truth.h), so the error is
// the localization's against the map around it; the error through the global alignment
// over every map vertex (which adds the map's own error) is reported beside it. Baseline in the same run: the merge's per-keyframe recognition and
// registration of the same keyframe, in process on the same store (no gRPC, no fusion).
//
//   localize_bench --server 127.0.0.1:PORT --store exomap.db --map W/exo-seed-21 \
//       --queries W/exo-seed-23 --outside W/human-seed-5 --count 200

#include <CLI/CLI.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "client/bundle/bundle.h"
#include "client/exomap_client.h"
#include "client/localization_client.h"
#include "core/common/stopwatch.h"
#include "core/io/tum.h"
#include "core/localization/localizer.h"
#include "core/merge/map_merger.h"
#include "core/store/map_store.h"
#include "storage/sqlite_store.h"
#include "tests/integration/map_truth.h"

namespace {

namespace fs = std::filesystem;
using exomap::client::LocalizeAnswer;
using exomap::client::LocalizeKeyframe;

using Walk = exomap::testing::SimulatedWalk;
using exomap::testing::MapTruth;

struct Args {
  std::string server, store, csv;
  std::vector<std::string> map_dirs, query_dirs, outside_dirs;
  std::string during_merge;  // a bundle to upload while single keyframes are localized
  int count = 200;
  int window = 5;
};

[[noreturn]] void Die(const std::string& message) {
  std::cerr << "localize_bench: " << message << "\n";
  std::exit(1);
}

std::vector<Walk> ReadScenario(const fs::path& dir) {
  auto walks = exomap::testing::ReadSimulatedWalks(dir);
  if (!walks.ok()) Die(walks.status().ToString());
  return std::move(*walks);
}

// One query: keyframes (the last is the one answered for) and its truth index.
struct Query {
  const Walk* walk = nullptr;
  std::vector<size_t> vertices;  // indices into the walk's vertices, oldest first
};

std::vector<Query> SampleQueries(const std::vector<Walk>& walks, int count, int window) {
  std::vector<std::pair<const Walk*, size_t>> all;
  for (const Walk& w : walks) {
    for (size_t i = static_cast<size_t>(window - 1); i < w.header.vertices.size(); ++i) {
      all.push_back({&w, i});
    }
  }
  std::vector<Query> queries;
  if (all.empty()) return queries;
  const double stride = std::max(1.0, static_cast<double>(all.size()) / count);
  for (double at = 0; at < all.size() && static_cast<int>(queries.size()) < count; at += stride) {
    const auto& [walk, last] = all[static_cast<size_t>(at)];
    Query q{walk, {}};
    for (int k = window - 1; k >= 0; --k) q.vertices.push_back(last - k);
    queries.push_back(q);
  }
  return queries;
}

std::vector<LocalizeKeyframe> KeyframesOf(const Query& q) {
  std::vector<LocalizeKeyframe> out;
  for (size_t i : q.vertices) {
    auto k = exomap::client::QueryFromBundle(q.walk->dir, q.walk->header,
                                             q.walk->header.vertices[i].id);
    if (!k.ok()) Die(k.status().ToString());
    out.push_back(std::move(*k));
  }
  if (out.size() == 1) out.front().T_odom_base.reset();
  return out;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

// What one run of a kind of query gave.
struct Tally {
  std::string name;
  int queries = 0, localized = 0, within = 0, wrong = 0;  // within 10 cm / 2°; > 0.5 m off
  int within_global = 0;
  std::vector<double> ms, errors;
  std::map<std::string, int> failures;
  std::map<int, int> registered;  // candidates registered per query -> queries

  void Print() const {
    std::printf("%-24s %5d queries  localized %5.1f %%  within 10cm/2deg %5.1f %% (global "
                "alignment %5.1f %%)  >0.5 m off: %d  median error %.3f m  p50 %.0f ms  p99 %.0f "
                "ms\n",
                name.c_str(), queries, 100.0 * localized / std::max(1, queries),
                100.0 * within / std::max(1, queries),
                100.0 * within_global / std::max(1, queries), wrong, Percentile(errors, 0.5),
                Percentile(ms, 0.5), Percentile(ms, 0.99));
    for (const auto& [reason, n] : failures) std::printf("    not localized: %s %d\n", reason.c_str(), n);
    std::printf("    candidates registered:");
    for (const auto& [candidates, n] : registered) std::printf(" %d: %d,", candidates, n);
    std::printf(" (candidates: queries)\n");
  }
};

void Score(const LocalizeAnswer& answer, const Query& q, const MapTruth& truth, bool inside,
           Tally* t) {
  ++t->queries;
  ++t->registered[answer.result.candidates];
  if (!answer.localized()) {
    ++t->failures[exomap::core::localization::LocalizeFailureName(answer.result.failure)];
    return;
  }
  ++t->localized;
  if (!inside) {
    ++t->wrong;
    return;
  }
  const Eigen::Isometry3d& world = q.walk->truth[q.vertices.back()];
  const auto e = exomap::testing::ErrorOf(answer.result.T_map_base, truth.LocalTruth(world));
  const auto g = exomap::testing::ErrorOf(answer.result.T_map_base, truth.GlobalTruth(world));
  t->errors.push_back(e.translation);
  if (e.Within(0.10, 2.0)) ++t->within;
  if (g.Within(0.10, 2.0)) ++t->within_global;
  if (e.translation > 0.5) ++t->wrong;
}

Tally RunLocalize(exomap::client::LocalizationClient& client, const std::vector<Query>& queries,
                  const MapTruth& truth, bool inside, const std::string& name) {
  Tally t;
  t.name = name;
  for (const Query& q : queries) {
    const std::vector<LocalizeKeyframe> keyframes = KeyframesOf(q);
    const exomap::core::Stopwatch watch;
    auto answer = client.Localize(keyframes, q.walk->header.camera);
    t.ms.push_back(watch.Milliseconds());
    if (!answer.ok()) Die(answer.status().ToString());
    Score(*answer, q, truth, inside, &t);
  }
  return t;
}

// TrackSession over whole walks: the answer after each keyframe, scored from the 5th on.
Tally RunTracking(exomap::client::LocalizationClient& client, const std::vector<Walk>& walks,
                  const MapTruth& truth) {
  Tally t;
  t.name = "TrackSession (kf >= 5)";
  const exomap::core::Stopwatch since_start;
  int sent = 0;
  for (const Walk& walk : walks) {
    auto stream = client.Track(walk.header.camera);
    for (size_t i = 0; i < walk.header.vertices.size(); ++i) {
      auto k = exomap::client::QueryFromBundle(walk.dir, walk.header, walk.header.vertices[i].id);
      if (!k.ok()) Die(k.status().ToString());
      const exomap::core::Stopwatch since_sent;
      auto answer = stream->Send(*k);
      if (!answer.ok()) Die(answer.status().ToString());
      ++sent;
      if (i < 4) continue;
      t.ms.push_back(since_sent.Milliseconds());
      Score(*answer, Query{&walk, {i}}, truth, true, &t);
    }
    if (auto s = stream->Finish(); !s.ok()) Die(s.ToString());
  }
  const double seconds = since_start.Seconds();
  std::printf("TrackSession throughput: %d keyframes in %.1f s = %.2f keyframes/s\n", sent,
              seconds, sent / seconds);
  return t;
}

// The baseline: recognition + registration of the same keyframes in process, as the merge
// registers each of a session's keyframes (the merge's full-scale SIFT; no gRPC, no image
// transfer, no fusion).
void RunBaseline(const std::string& store_path, const std::vector<Query>& queries) {
  auto store = exomap::storage::SqliteStore::Open(store_path);
  if (!store.ok()) Die(store.status().ToString());
  auto head = (*store)->LoadHead();
  if (!head.ok()) Die(head.status().ToString());
  auto blob = (*store)->GetMapBlob(exomap::core::kVocabularyBlob);
  if (!blob.ok()) Die(blob.status().ToString());
  auto vocabulary = exomap::core::recognition::Vocabulary::Deserialize(*blob);
  if (!vocabulary.ok()) Die(vocabulary.status().ToString());
  exomap::core::merge::MapMerger merger;
  if (auto s = merger.Rebuild(**store, *head, *vocabulary); !s.ok()) Die(s.ToString());
  exomap::core::localization::LocalizationIndex index{
      merger.shared_vocabulary(), merger.shared_database(), merger.indexed_sessions(), {}};
  for (const std::string& id : index.sessions) {
    auto header = (*store)->GetSessionHeader(id);
    if (header.ok()) index.cameras[id] = header->camera;
  }
  std::vector<double> ms;
  for (const Query& q : queries) {
    const Walk& w = *q.walk;
    auto k = exomap::client::ReadBundleKeyframe(w.dir, w.header, w.header.vertices[q.vertices.back()].id);
    if (!k.ok()) Die(k.status().ToString());
    exomap::core::localization::QueryKeyframe query;
    query.camera = w.header.camera;
    const exomap::core::Stopwatch watch;
    cv::Mat buffer(1, static_cast<int>(k->color_png.size()), CV_8UC1, k->color_png.data());
    query.grey = cv::imdecode(buffer, cv::IMREAD_GRAYSCALE);
    int candidates = 0;
    exomap::core::localization::LocalizeOptions as_the_merge;
    as_the_merge.sift = exomap::core::registration::SiftOptions{};
    as_the_merge.registrations_per_round = as_the_merge.top_k;  // every candidate, no early stop
    auto h = exomap::core::localization::HypothesesOf(query, 0, index, *head, **store,
                                                      as_the_merge, &candidates);
    ms.push_back(watch.Milliseconds());
    if (!h.ok()) Die(h.status().ToString());
  }
  std::printf("%-24s %5zu queries  p50 %.0f ms  p99 %.0f ms\n", "baseline (in process)",
              ms.size(), Percentile(ms, 0.5), Percentile(ms, 0.99));
}

// Localize during a merge: uploads `bundle` and, while its merge runs, localizes the
// single-keyframe queries again, back to back; each answer that started after the upload
// was stored and ended before the merge did is compared with the same query's idle time
// from `idle` (same run, same daemon). The excess is what a merge costs a query: sharing
// the 2 cores, and any wait on something the merge holds.
void RunDuringMerge(exomap::client::ExomapClient& client,
                    exomap::client::LocalizationClient& localizer,
                    const std::vector<Query>& queries, const Tally& idle,
                    const std::string& bundle) {
  std::atomic<bool> merging{false}, merged{false};
  std::string outcome;
  double merge_s = 0;
  std::thread uploader([&] {
    auto up = client.UploadBundle(bundle);
    if (!up.ok()) Die(up.status().ToString());
    const exomap::core::Stopwatch watch;
    merging = true;
    auto done = client.WatchSession(up->session.id);
    merge_s = watch.Seconds();
    outcome = done.ok() ? exomap::core::SessionStateName(done->state) : done.status().ToString();
    merged = true;
  });
  std::vector<double> during, idle_same, excess;
  for (size_t i = 0; !merged; i = (i + 1) % queries.size()) {
    const std::vector<LocalizeKeyframe> keyframes = KeyframesOf(queries[i]);
    const bool started_in_merge = merging;
    const exomap::core::Stopwatch watch;
    auto answer = localizer.Localize(keyframes, queries[i].walk->header.camera);
    const double ms = watch.Milliseconds();
    if (!answer.ok()) Die(answer.status().ToString());
    if (!started_in_merge || merged) continue;
    during.push_back(ms);
    idle_same.push_back(idle.ms[i]);
    excess.push_back(ms - idle.ms[i]);
  }
  uploader.join();
  std::printf("during a merge (%s, %.1f s): %zu queries  p50 %.0f ms  p99 %.0f ms; the same "
              "queries idle p50 %.0f ms  p99 %.0f ms; excess p50 %.0f ms  p99 %.0f ms  max %.0f ms\n",
              outcome.c_str(), merge_s, during.size(), Percentile(during, 0.5),
              Percentile(during, 0.99), Percentile(idle_same, 0.5), Percentile(idle_same, 0.99),
              Percentile(excess, 0.5), Percentile(excess, 0.99), Percentile(excess, 1.0));
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  CLI::App app{"localize_bench: Localize and TrackSession on held-out walks through exomapd"};
  app.add_option("--server", a.server, "exomapd address HOST:PORT")->required();
  app.add_option("--store", a.store, "the daemon's SQLite store (for the in-process baseline)");
  app.add_option("--map", a.map_dirs, "scenario folders whose sessions the map holds")->required();
  app.add_option("--queries", a.query_dirs, "scenario folders of held-out walks")->required();
  app.add_option("--outside", a.outside_dirs, "scenario folders of another building");
  app.add_option("--count", a.count, "queries of each kind")->capture_default_str();
  app.add_option("--window", a.window, "keyframes of a multi-keyframe query")->capture_default_str();
  app.add_option("--during-merge", a.during_merge,
                 "a bundle (not in the map) to upload at the end; single keyframes are "
                 "localized again while it merges");
  CLI11_PARSE(app, argc, argv);

  exomap::client::ExomapClient client(a.server);
  std::vector<Walk> map_walks, query_walks, outside_walks;
  for (const auto& d : a.map_dirs) for (auto& w : ReadScenario(d)) map_walks.push_back(std::move(w));
  for (const auto& d : a.query_dirs) for (auto& w : ReadScenario(d)) query_walks.push_back(std::move(w));
  for (const auto& d : a.outside_dirs) for (auto& w : ReadScenario(d)) outside_walks.push_back(std::move(w));
  auto fetched = MapTruth::Fetch(client, map_walks);
  if (!fetched.ok()) Die(fetched.status().ToString());
  const MapTruth& truth = *fetched;
  std::printf("map: %zu vertices with ground truth\n", truth.size());

  exomap::client::LocalizationClient localizer(client.channel(), std::chrono::seconds(30));
  const std::vector<Query> singles = SampleQueries(query_walks, a.count, 1);
  const std::vector<Query> multis = SampleQueries(query_walks, a.count, a.window);
  const Tally single = RunLocalize(localizer, singles, truth, true, "Localize 1 keyframe");
  single.Print();
  RunLocalize(localizer, multis, truth, true, "Localize " + std::to_string(a.window) + " keyframes")
      .Print();
  if (!outside_walks.empty()) {
    RunLocalize(localizer, SampleQueries(outside_walks, a.count, 1), truth, false,
                "outside, 1 keyframe").Print();
    RunLocalize(localizer, SampleQueries(outside_walks, a.count, a.window), truth, false,
                "outside, " + std::to_string(a.window) + " keyframes").Print();
  }
  RunTracking(localizer, query_walks, truth).Print();
  if (!a.store.empty()) RunBaseline(a.store, singles);
  if (!a.during_merge.empty()) RunDuringMerge(client, localizer, singles, single, a.during_merge);
  return 0;
}
