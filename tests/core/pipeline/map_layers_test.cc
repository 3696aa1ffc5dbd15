// The layer update of a merge, on a real SQLite store: with settled sessions and moved
// sessions cast again, the lifelong map and the change report must be what the full fold over
// every session's freshly cast octree gives at the same poses, voxel for voxel (re-placed by
// resampling instead: within a voxel); the work per merge must not grow with the number of
// sessions, and a builder reloaded from the store must continue exactly as one that never
// stopped.

#include "core/pipeline/map_layers.h"

#include <gtest/gtest.h>

#include "core/change/octree_voxels.h"
#include "core/store/cloud_blob.h"
#include "storage/sqlite_store.h"
#include "tests/core/change/box_scene.h"
#include "tests/core/change/octree_compare.h"
#include "tests/storage/store_test_util.h"

namespace exomap::core::pipeline {
namespace {

namespace scene = change::testing;
using change::testing::FractionWithinOneVoxel;
using change::testing::OccupiedKeys;

constexpr int kSessions = 7;
constexpr int kActive = 2;

const scene::Box kOldCrate = scene::Crate(1.2, 0.8), kNewCrate = scene::Crate(-2.0, 1.8);

// The room with one crate, which moves across the room from the fourth walk on (away from
// the walked lines, so the body never carves it).
std::vector<scene::Box> WorldOfWalk(int walk) {
  std::vector<scene::Box> boxes = scene::Room(0, 0);
  boxes.push_back(walk < 3 ? kOldCrate : kNewCrate);
  return boxes;
}

Pose At(double x, double y, double yaw) {
  Pose p;
  p.translation = Eigen::Vector3d(x, y, 1.0);
  p.rotation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  return p;
}

// Walk k: three keyframes on a line across the room, each seeing the room from its base.
Session MakeWalk(int walk) {
  Session s;
  s.header.id = "walk-" + std::to_string(walk);
  s.header.name = s.header.id;
  s.header.camera = {64, 48, 50, 50, 32, 24, 1000.0, Pose(), 0};
  const std::vector<scene::Box> world = WorldOfWalk(walk);
  for (int j = 0; j < 3; ++j) {
    const double t = j - 1.0;
    const Pose pose = At(0.9 * t, -1.2 + 0.35 * walk - 0.2 * t, 0.1 * walk);
    s.header.vertices.push_back({j, 1.0 * j, pose, "room"});
    if (j > 0) {
      Edge e;
      e.from = j - 1;
      e.to = j;
      e.T_from_to = Pose::FromIsometry(s.header.vertices[j - 1].T_m_b.ToIsometry().inverse() *
                                       pose.ToIsometry());
      s.header.edges.push_back(e);
    }
    Keyframe& k = s.keyframes.emplace_back();
    k.vertex_id = j;
    const Eigen::Isometry3f base_map = pose.ToIsometry().inverse().cast<float>();
    for (const Eigen::Vector3f& p : scene::ScanBoxes(world, pose.translation, 3.0).points) {
      k.cloud.push_back(base_map * p);
    }
  }
  return s;
}

// A small rigid correction, different at every merge, as loop closures give.
Eigen::Isometry3d Nudge(int merge) {
  return Eigen::Translation3d(0.02 * (merge % 3 + 1), -0.01, 0.0) *
         Eigen::AngleAxisd(0.003 * (merge % 2 ? 1 : -1), Eigen::Vector3d::UnitZ());
}

// The states of kSessions merges: walk k added at its own poses; the merge moves the
// kActive - 1 newest earlier sessions by a nudge and holds older ones, as a merge with
// MergeOptions::active_sessions = kActive does.
std::vector<MapState> MergeStates(const std::vector<Session>& walks) {
  std::vector<MapState> states;
  MapState state;
  for (int k = 0; k < kSessions; ++k) {
    state.version = k + 1;
    for (size_t i = state.sessions.size() > kActive - 1 ? state.sessions.size() - (kActive - 1) : 0;
         i < state.sessions.size(); ++i) {
      for (auto& [key, pose] : state.poses) {
        if (key.first == state.sessions[i]) pose = Pose::FromIsometry(Nudge(k) * pose.ToIsometry());
      }
    }
    state.sessions.push_back(walks[k].header.id);
    for (const Vertex& v : walks[k].header.vertices)
      state.poses[{walks[k].header.id, v.id}] = v.T_m_b;
    states.push_back(state);
  }
  return states;
}

// Occupied voxels of `tree` whose centres lie in `box` grown by a voxel.
size_t OccupiedIn(const octomap::OcTree& tree, const scene::Box& box) {
  const scene::Box grown(box.min().array() - 0.05, box.max().array() + 0.05);
  size_t n = 0;
  change::ForEachOccupiedVoxel(tree, [&](const octomap::OcTreeKey& k) {
    const octomap::point3d c = tree.keyToCoord(k);
    n += grown.contains(Eigen::Vector3d(c.x(), c.y(), c.z()));
  });
  return n;
}

class MapLayersTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto store = storage::SqliteStore::Open(dir_.File("exomap.db"));
    ASSERT_TRUE(store.ok()) << store.status().message();
    store_ = std::move(store).value();
    for (int k = 0; k < kSessions; ++k) {
      walks_.push_back(MakeWalk(k));
      ASSERT_TRUE(store_->PutSession(walks_.back(), "digest-" + std::to_string(k)).ok());
    }
    states_ = MergeStates(walks_);
    options_.active_sessions = kActive;
  }

  // Runs merges [from, to) on `builder`, committing each version; returns the reports.
  std::vector<LayerUpdateReport> Merge(MapLayerBuilder& builder, int from, int to) {
    std::vector<LayerUpdateReport> reports;
    for (int k = from; k < to; ++k) {
      const MapState head = k > 0 ? states_[k - 1] : MapState();
      LayerUpdateReport& report = reports.emplace_back();
      auto layers = builder.Compute(*store_, head, states_[k], walks_[k].header.id, &report);
      EXPECT_TRUE(layers.ok()) << layers.status().message();
      if (!layers.ok()) return reports;
      EXPECT_TRUE(store_
                      ->CommitVersion(states_[k], walks_[k].header.id, SessionState::kMerged, "",
                                      LayerBlobs(*layers))
                      .ok());
      builder.Accept(std::move(layers).value());
    }
    return reports;
  }

  // The full fold over every session, each octree cast from its rays at the final poses.
  change::ChangeResult FullFold() {
    std::vector<std::shared_ptr<const octomap::OcTree>> trees;
    std::vector<const octomap::OcTree*> raw;
    const MapState& last = states_.back();
    for (const std::string& id : last.sessions) {
      std::map<int64_t, Pose> poses;
      for (const auto& [key, pose] : last.poses) {
        if (key.first == id) poses[key.second] = pose;
      }
      auto submap = BuildSessionSubmap(*store_, id, poses, options_.session_maps.build);
      EXPECT_TRUE(submap.ok());
      trees.push_back(submap->tree);
      raw.push_back(trees.back().get());
    }
    auto fold = change::ReplayLifelong(nullptr, raw, options_.change);
    EXPECT_TRUE(fold.ok());
    return std::move(fold).value();
  }

  storage::testing::TempDir dir_;
  std::unique_ptr<storage::SqliteStore> store_;
  std::vector<Session> walks_;
  std::vector<MapState> states_;
  MapLayerOptions options_;
};

TEST_F(MapLayersTest, SettledFoldEqualsTheFullFoldAtTheSamePoses) {
  MapLayerBuilder builder(options_);
  Merge(builder, 0, kSessions);
  const change::ChangeResult full = FullFold();
  const MapLayers& layers = builder.head();
  ASSERT_TRUE(layers.lifelong && layers.removed && layers.added && layers.settled);
  // Moved sessions are cast again, so the map and the last merge's change report are the
  // full fold's, voxel for voxel and log-odds for log-odds.
  EXPECT_EQ(change::SerializeOctree(*layers.lifelong), change::SerializeOctree(*full.lifelong));
  EXPECT_EQ(change::SerializeOctree(*layers.removed), change::SerializeOctree(*full.removed));
  EXPECT_EQ(change::SerializeOctree(*layers.added), change::SerializeOctree(*full.added));
  // The crate moved at walk 4: the lifelong map has it at its new place.
  EXPECT_GT(OccupiedIn(*layers.lifelong, kNewCrate), 100);
  EXPECT_EQ(layers.settled_sessions.ids.size(), size_t{kSessions - kActive});
}

TEST_F(MapLayersTest, ResampledSessionsKeepTheFullFoldWithinAVoxel) {
  options_.session_maps.moved = MovedSessionMaps::kResample;
  MapLayerBuilder builder(options_);
  Merge(builder, 0, kSessions);
  const change::ChangeResult full = FullFold();
  const MapLayers& layers = builder.head();
  ASSERT_TRUE(layers.lifelong && layers.removed && layers.settled);
  const octomap::KeySet ours = OccupiedKeys(*layers.lifelong),
                        theirs = OccupiedKeys(*full.lifelong);
  EXPECT_GT(FractionWithinOneVoxel(ours, theirs), 0.99);
  EXPECT_GT(FractionWithinOneVoxel(theirs, ours), 0.99);
  // Resampling keeps a surface within a voxel but not voxel for voxel: on this scene each
  // re-placed octree holds up to 2.5 % more occupied voxels than one cast at the same poses,
  // and the fold of seven 5.9 % more.
  EXPECT_NEAR(double(ours.size()) / theirs.size(), 1.0, 0.08);
  const double removed = OccupiedKeys(*layers.removed).size();
  EXPECT_NEAR(removed, double(full.counts.removed), std::max(20.0, 0.05 * full.counts.removed));
  const double new_place = OccupiedIn(*full.lifelong, kNewCrate);
  const double old_place = OccupiedIn(*full.lifelong, kOldCrate);
  EXPECT_GT(new_place, 100);
  EXPECT_NEAR(OccupiedIn(*layers.lifelong, kNewCrate), new_place, 0.2 * new_place);
  EXPECT_NEAR(OccupiedIn(*layers.lifelong, kOldCrate), old_place, 0.1 * old_place + 10);
}

TEST_F(MapLayersTest, EachMergeFoldsAFewSessionsAndCastsOnlyTheNewAndTheMovedOnes) {
  MapLayerBuilder builder(options_);
  const std::vector<LayerUpdateReport> reports = Merge(builder, 0, kSessions);
  ASSERT_EQ(reports.size(), size_t{kSessions});
  for (size_t k = 1; k < reports.size(); ++k) {
    SCOPED_TRACE("merge " + std::to_string(k + 1));
    EXPECT_TRUE(reports[k].replayed) << "the nudge moves the active session";
    EXPECT_FALSE(reports[k].settled_rebuilt);
    EXPECT_LE(reports[k].sessions_folded, size_t{kActive + 1}) << "bounded, not every session";
    // The new session, and the active one the nudge moved; never a settled one.
    EXPECT_GE(reports[k].octrees.built, 2);
    EXPECT_LE(reports[k].octrees.built, kActive + 1);
    EXPECT_EQ(reports[k].octrees.resampled, 0);
    EXPECT_FALSE(reports[k].changed_regions.empty()) << "terrain repaired, not rebuilt";
  }
}

TEST_F(MapLayersTest, ResamplingCastsOnlyTheNewSessionsRays) {
  options_.session_maps.moved = MovedSessionMaps::kResample;
  MapLayerBuilder builder(options_);
  const std::vector<LayerUpdateReport> reports = Merge(builder, 0, kSessions);
  for (size_t k = 1; k < reports.size(); ++k) {
    SCOPED_TRACE("merge " + std::to_string(k + 1));
    EXPECT_LE(reports[k].sessions_folded, size_t{kActive + 1});
    EXPECT_EQ(reports[k].octrees.built, 1) << "rays are cast for the new session only";
    EXPECT_GE(reports[k].octrees.resampled, 1);
  }
}

TEST_F(MapLayersTest, TheFullReplayBaselineGivesTheSameMap) {
  MapLayerBuilder ours(options_);
  Merge(ours, 0, kSessions);
  MapLayerOptions baseline = options_;
  baseline.full_replay = true;
  MapLayerBuilder full(baseline);
  std::vector<LayerUpdateReport> reports;
  for (int k = 0; k < kSessions; ++k) {
    auto layers = full.Compute(*store_, k ? states_[k - 1] : MapState(), states_[k],
                               walks_[k].header.id, &reports.emplace_back());
    ASSERT_TRUE(layers.ok());
    full.Accept(std::move(layers).value());
  }
  EXPECT_EQ(reports.back().sessions_folded, size_t{kSessions}) << "the baseline folds everything";
  EXPECT_EQ(change::SerializeOctree(*ours.head().lifelong),
            change::SerializeOctree(*full.head().lifelong));
  EXPECT_EQ(change::SerializeOctree(*ours.head().removed),
            change::SerializeOctree(*full.head().removed));
  EXPECT_EQ(change::SerializeOctree(*ours.head().added),
            change::SerializeOctree(*full.head().added));
}

TEST_F(MapLayersTest, AReloadedBuilderContinuesByteForByte) {
  MapLayerBuilder straight(options_);
  Merge(straight, 0, kSessions);
  const std::string expected = change::SerializeOctree(*straight.head().lifelong);

  // Same store: the versions and submaps committed above are replaced by a second run.
  storage::testing::TempDir other;
  auto store = storage::SqliteStore::Open(other.File("exomap.db"));
  ASSERT_TRUE(store.ok());
  store_ = std::move(store).value();
  for (int k = 0; k < kSessions; ++k)
    ASSERT_TRUE(store_->PutSession(walks_[k], "d" + std::to_string(k)).ok());
  MapLayerBuilder first(options_);
  Merge(first, 0, 4);
  auto loaded = LoadLayers(*store_, *store_, states_[3], options_);
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  EXPECT_EQ(loaded->settled_sessions, first.head().settled_sessions);
  MapLayerBuilder restarted(options_);  // a new daemon: empty cache, layers from the store
  restarted.Reset(std::move(loaded).value());
  const std::vector<LayerUpdateReport> reports = Merge(restarted, 4, kSessions);
  for (const LayerUpdateReport& r : reports) EXPECT_FALSE(r.settled_rebuilt);
  EXPECT_EQ(change::SerializeOctree(*restarted.head().lifelong), expected);
}

TEST_F(MapLayersTest, WorkersDoNotChangeTheLayers) {
  options_.workers = 1;
  MapLayerBuilder one(options_);
  Merge(one, 0, 4);
  options_.workers = 3;
  MapLayerBuilder three(options_);  // reads the submaps `one` stored instead of casting rays
  for (int k = 0; k < 4; ++k) {
    auto layers = three.Compute(*store_, k ? states_[k - 1] : MapState(), states_[k],
                                walks_[k].header.id, nullptr);
    ASSERT_TRUE(layers.ok());
    three.Accept(std::move(layers).value());
  }
  EXPECT_EQ(change::SerializeOctree(*three.head().lifelong),
            change::SerializeOctree(*one.head().lifelong));
}

TEST_F(MapLayersTest, ABentSessionIsCastAgainAndTheCacheStaysWithinItsBound) {
  options_.session_maps.moved = MovedSessionMaps::kResample;
  options_.session_maps.cache_bytes = 1;  // keeps only the octree in use
  MapLayerBuilder builder(options_);
  Merge(builder, 0, 2);
  // Merge 3 pulls one vertex of walk 2 sideways by 20 cm: no rigid correction explains it.
  MapState bent = states_[2];
  bent.poses[{walks_[1].header.id, 2}].translation.y() += 0.2;
  LayerUpdateReport report;
  auto layers = builder.Compute(*store_, states_[1], bent, walks_[2].header.id, &report);
  ASSERT_TRUE(layers.ok());
  EXPECT_EQ(report.octrees.built, 2) << "the new session and the bent one";
  // The first walk, settling now, was moved by merge 2: re-placed from its stored submap (the cache
  // of one byte keeps nothing between merges), not cast again.
  EXPECT_EQ(report.octrees.resampled, 1);
  const int64_t one_tree = static_cast<int64_t>(layers->lifelong->memoryUsage());
  EXPECT_LT(builder.cached_bytes(), 2 * one_tree);
}

}  // namespace
}  // namespace exomap::core::pipeline
