// Intra-session loop proposals: a session uploaded with drifting odometry and no loop edges
// of its own gains loop edges from the merge, and its trajectory gets closer to the truth.
#include "core/merge/intra_session_loops.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/core/merge/merge_test_world.h"

namespace exomap::core::merge {
namespace {

// RMS position error of the session's poses in `state` against its true map-frame positions.
double Ate(const MapState& state, const sim::SessionSimResult& s) {
  const auto truth = testing::TruePositionsIn(s, s);
  double sum = 0;
  const auto& vertices = s.session.header.vertices;
  for (size_t i = 0; i < vertices.size(); ++i) {
    sum += (state.poses.at({s.session.header.id, vertices[i].id}).translation - truth[i])
               .squaredNorm();
  }
  return std::sqrt(sum / vertices.size());
}

// Two laps of the lab with strong odometry drift, uploaded without any loop edge.
class IntraSessionLoopTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ = new sim::World(sim::testing::TestWorld());
    auto renderer = sim::Renderer::Create(*world_);
    ASSERT_TRUE(renderer.ok()) << renderer.status().ToString();
    renderer_ = renderer->release();
    auto store = testing::OpenTempStore("loops");
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    store_ = store->release();
    sim::WalkSpec walk;
    walk.waypoints = {{1.0, 1.0}, {3.6, 1.8}, {5.3, 2.0}, {5.0, 4.2}, {1.5, 4.2}, {1.0, 2.0},
                      {3.6, 1.8}, {5.3, 2.0}, {5.0, 4.2}, {1.5, 4.2}};
    sim::SessionSimOptions o;
    o.camera = sim::DefaultThighCamera(320, 240);
    o.seed = 31;
    o.name = "two laps";
    o.odometry.translation_drift = 0.04;
    o.odometry.yaw_drift = 0.008;
    o.loops.max_distance = 0;  // odometry only: the uploader closed no loop
    auto s = testing::SimulateAndStoreWith(*world_, *renderer_, walk, o, store_->store.get());
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    session_ = new sim::SessionSimResult(std::move(*s));
    SessionStore& st = *store_->store;
    const std::string& id = session_->session.header.id;
    ASSERT_TRUE(ComputeKeyframeFeatures(st, id, nullptr).ok());
    recognition::VocabularyTrainingOptions vo;
    vo.k = 8;
    vo.levels = 3;
    auto vocabulary = TrainVocabularyFromSessions(st, {id}, vo);
    ASSERT_TRUE(vocabulary.ok()) << vocabulary.status().ToString();
    merger_ = new MapMerger();
    ASSERT_TRUE(merger_->Rebuild(st, MapState{}, *vocabulary).ok());
  }
  static void TearDownTestSuite() {
    delete merger_;
    delete session_;
    delete store_;
    delete renderer_;
    delete world_;
  }
  void SetUp() override {
    if (session_ == nullptr) GTEST_FAIL() << "the session could not be simulated";
  }

  static inline sim::World* world_ = nullptr;
  static inline sim::Renderer* renderer_ = nullptr;
  static inline testing::TempStore* store_ = nullptr;
  static inline sim::SessionSimResult* session_ = nullptr;
  static inline MapMerger* merger_ = nullptr;
};

TEST_F(IntraSessionLoopTest, DriftingOdometryOnlySessionGainsLoopEdgesAndLowerError) {
  ASSERT_EQ(session_->loop_edges, 0);
  const SessionHeader& h = session_->session.header;
  MergeOptions without;
  without.loops.enabled = false;
  auto plain = merger_->Merge(*store_->store, MapState{}, h.id, without);
  ASSERT_TRUE(plain.ok()) << plain.status().ToString();
  ASSERT_TRUE(plain->accepted) << plain->reason;
  EXPECT_EQ(plain->diagnostics.loop_edges_added, 0);

  auto looped = merger_->Merge(*store_->store, MapState{}, h.id);
  ASSERT_TRUE(looped.ok()) << looped.status().ToString();
  ASSERT_TRUE(looped->accepted) << looped->reason;
  const MergeDiagnostics& d = looped->diagnostics;
  const double ate_plain = Ate(plain->state, *session_);
  const double ate_looped = Ate(looped->state, *session_);
  std::printf(
      "%zu keyframes, %.1f m: %d loop candidates, %d/%d registrations accepted, %d loop edges "
      "(%.2f s); ATE odometry %.3f m, with loops %.3f m\n",
      h.vertices.size(), session_->path_length, d.loop_candidates_queried,
      d.loop_registrations_accepted, d.loop_registrations_attempted, d.loop_edges_added,
      d.seconds.loop_recognition + d.seconds.loop_registration, ate_plain, ate_looped);
  EXPECT_GE(d.loop_edges_added, 5);
  EXPECT_LT(ate_looped, 0.6 * ate_plain);
  // The loops are kept in the map state (both ends in the session), the first vertex stays
  // where the uploader put it: it defines the map frame.
  int intra = 0;
  for (const InterSessionEdge& e : looped->state.inter_session_edges) {
    EXPECT_TRUE(e.is_intra_session());
    EXPECT_EQ(e.from_session, h.id);
    intra += e.is_intra_session();
  }
  EXPECT_EQ(intra, d.loop_edges_added);
  const Pose& first = looped->state.poses.at({h.id, h.vertices.front().id});
  EXPECT_LT((first.translation - h.vertices.front().T_m_b.translation).norm(), 1e-9);
}

TEST_F(IntraSessionLoopTest, LoopsSkipTemporalNeighbours) {
  MergeOptions options;
  options.loops.min_vertex_gap = 15;
  MergeDiagnostics d;
  auto header = store_->store->GetSessionHeader(session_->session.header.id);
  ASSERT_TRUE(header.ok());
  auto merged = merger_->Merge(*store_->store, MapState{}, header->id, options);
  ASSERT_TRUE(merged.ok() && merged->accepted);
  std::map<int64_t, double> time;
  for (const Vertex& v : header->vertices) time[v.id] = v.timestamp;
  ASSERT_FALSE(merged->state.inter_session_edges.empty());
  for (const InterSessionEdge& e : merged->state.inter_session_edges) {
    EXPECT_GT(std::abs(e.to_vertex - e.from_vertex), 15);
    EXPECT_GT(std::abs(time[e.to_vertex] - time[e.from_vertex]), options.loops.min_time_gap_s);
  }
}

TEST_F(IntraSessionLoopTest, BadLoopOptionsAreRefused) {
  MergeOptions options;
  options.loops.top_k = 0;
  auto merged = merger_->Merge(*store_->store, MapState{}, session_->session.header.id, options);
  EXPECT_EQ(merged.status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace exomap::core::merge
