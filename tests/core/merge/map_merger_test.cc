#include "core/merge/map_merger.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "client/bundle/synthetic_bundle.h"
#include "core/merge/merge_graph.h"
#include "core/recognition/bow_vector.h"
#include "tests/core/merge/merge_test_world.h"

namespace exomap::core::merge {
namespace {

using testing::SimulateAndStore;

// Two overlapping walks in the lab of the simulator's test world, merged in order.
class MergeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ = new sim::World(sim::testing::TestWorld());
    auto renderer = sim::Renderer::Create(*world_);
    ASSERT_TRUE(renderer.ok()) << renderer.status().ToString();
    renderer_ = renderer->release();
    auto store = testing::OpenTempStore("test");
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    store_ = store->release();
    // The map session drifts little (a well-surveyed first walk), so that the map frame is
    // close to the truth and the merged session's error shows the merge's own accuracy.
    sim::OdometryNoiseOptions low_drift;
    low_drift.translation_drift = 0.002;
    low_drift.yaw_drift = 0.0003;
    low_drift.bias_walk = 0.0005;
    low_drift.translation_white = 0.001;
    low_drift.rotation_white = 0.0005;
    auto a =
        SimulateAndStore(*world_, *renderer_,
                         {{1.0, 1.0}, {3.6, 1.8}, {5.3, 2.0}, {5.0, 4.2}, {1.5, 4.2}, {1.0, 2.0}},
                         11, "lab loop", store_->store.get(), low_drift);
    ASSERT_TRUE(a.ok()) << a.status().ToString();
    s1_ = new sim::SessionSimResult(std::move(*a));
    auto b = SimulateAndStore(*world_, *renderer_,
                              {{5.0, 4.0}, {1.6, 4.0}, {1.2, 2.0}, {1.5, 1.2}, {4.0, 1.6}}, 22,
                              "lab return", store_->store.get());
    ASSERT_TRUE(b.ok()) << b.status().ToString();
    s2_ = new sim::SessionSimResult(std::move(*b));

    SessionStore& st = *store_->store;
    for (const auto* s : {s1_, s2_}) {
      auto f = ComputeKeyframeFeatures(st, s->session.header.id, nullptr);
      ASSERT_TRUE(f.ok()) << f.status().ToString();
    }
    recognition::VocabularyTrainingOptions vo;
    vo.k = 8;
    vo.levels = 3;
    auto vocabulary =
        TrainVocabularyFromSessions(st, {s1_->session.header.id, s2_->session.header.id}, vo);
    ASSERT_TRUE(vocabulary.ok()) << vocabulary.status().ToString();
    vocabulary_ = new recognition::Vocabulary(std::move(*vocabulary));

    merger_ = new MapMerger();
    ASSERT_TRUE(merger_->Rebuild(st, MapState{}, *vocabulary_).ok());
    auto r1 = merger_->Merge(st, MapState{}, s1_->session.header.id);
    ASSERT_TRUE(r1.ok()) << r1.status().ToString();
    ASSERT_TRUE(r1->accepted) << r1->reason;
    ASSERT_TRUE(merger_->Commit(*r1).ok());
    state1_ = new MapState(r1->state);
    auto r2 = merger_->Merge(st, *state1_, s2_->session.header.id);
    ASSERT_TRUE(r2.ok()) << r2.status().ToString();
    result2_ = new MergeResult(std::move(*r2));
    if (result2_->accepted) {
      ASSERT_TRUE(merger_->Commit(*result2_).ok());
    }
  }
  static void TearDownTestSuite() {
    delete result2_;
    delete state1_;
    delete merger_;
    delete vocabulary_;
    delete s2_;
    delete s1_;
    delete store_;
    delete renderer_;
    delete world_;
  }
  void SetUp() override {
    if (result2_ == nullptr) GTEST_FAIL() << "the shared sessions could not be merged";
  }
  SessionStore& store() { return *store_->store; }

  static inline sim::World* world_ = nullptr;
  static inline sim::Renderer* renderer_ = nullptr;
  static inline testing::TempStore* store_ = nullptr;
  static inline sim::SessionSimResult *s1_ = nullptr, *s2_ = nullptr;
  static inline recognition::Vocabulary* vocabulary_ = nullptr;
  static inline MapMerger* merger_ = nullptr;
  static inline MapState* state1_ = nullptr;
  static inline MergeResult* result2_ = nullptr;
};

// A manual inter-session constraint: identity relative pose, information `weight` * I.
InterSessionEdge MakeEdge(const std::string& from_session, int64_t from_vertex,
                          const std::string& to_session, int64_t to_vertex, double weight) {
  InterSessionEdge e;
  e.from_session = from_session;
  e.from_vertex = from_vertex;
  e.to_session = to_session;
  e.to_vertex = to_vertex;
  e.information = Matrix6d::Identity() * weight;
  return e;
}

// RMS position error of a session's poses in `state` against true map-frame positions.
double Ate(const MapState& state, const SessionHeader& header,
           const std::vector<Eigen::Vector3d>& truth) {
  double sum = 0;
  for (size_t i = 0; i < header.vertices.size(); ++i) {
    const Pose& p = state.poses.at({header.id, header.vertices[i].id});
    sum += (p.translation - truth[i]).squaredNorm();
  }
  return std::sqrt(sum / header.vertices.size());
}

TEST_F(MergeTest, FirstSessionDefinesTheMapFrame) {
  const SessionHeader& h = s1_->session.header;
  EXPECT_EQ(state1_->version, 1);
  ASSERT_EQ(state1_->sessions, std::vector<std::string>{h.id});
  ASSERT_EQ(state1_->poses.size(), h.vertices.size());
  for (const Vertex& v : h.vertices) EXPECT_EQ(state1_->poses.at({h.id, v.id}), v.T_m_b);
  EXPECT_TRUE(state1_->disconnected.empty());
}

TEST_F(MergeTest, OverlappingSessionMergesAndMatchesGroundTruth) {
  const MergeResult& r = *result2_;
  const MergeDiagnostics& d = r.diagnostics;
  std::printf(
      "merge 2: %d keyframes, %d candidates, %d/%d registrations accepted, %d edges, "
      "%d inliers max; %.2f s (registration %.2f s, pose graph %.3f s)\n",
      d.keyframes, d.candidates_queried, d.registrations_accepted, d.registrations_attempted,
      d.edges_added, d.max_inliers, d.seconds.total, d.seconds.registration, d.seconds.pose_graph);
  std::printf("intra-session loops: %d candidates, %d/%d registrations accepted, %d loop edges\n",
              d.loop_candidates_queried, d.loop_registrations_accepted,
              d.loop_registrations_attempted, d.loop_edges_added);
  for (const auto& [name, n] : d.loop_registration_failures) std::printf("  %s %d\n", name.c_str(), n);
  ASSERT_TRUE(r.accepted) << r.reason;
  EXPECT_EQ(r.session_state, SessionState::kMerged) << r.session_reason;
  EXPECT_EQ(r.state.version, 2);
  EXPECT_TRUE(r.state.disconnected.empty());
  EXPECT_GE(d.edges_added, 3);

  const SessionHeader& h = s2_->session.header;
  const auto truth = testing::TruePositionsIn(*s1_, *s2_);
  const double ate = Ate(r.state, h, truth);
  // Raw odometry placed with the TRUE alignment of its frame: only its drift remains.
  const Eigen::Isometry3d map1_T_map2 = s1_->world_T_map.inverse() * s2_->world_T_map;
  double raw = 0;
  for (size_t i = 0; i < h.vertices.size(); ++i) {
    raw +=
        ((map1_T_map2 * h.vertices[i].T_m_b.ToIsometry()).translation() - truth[i]).squaredNorm();
  }
  raw = std::sqrt(raw / h.vertices.size());
  const auto truth1 = testing::TruePositionsIn(*s1_, *s1_);
  const double ate1 = Ate(r.state, s1_->session.header, truth1);
  // Registration accuracy: each new edge against the true relative pose.
  std::vector<double> edge_errors;
  for (const InterSessionEdge& e : r.state.inter_session_edges) {
    auto find = [](const sim::SessionSimResult& s, int64_t id) {
      for (size_t i = 0; i < s.session.header.vertices.size(); ++i) {
        if (s.session.header.vertices[i].id == id) return s.ground_truth[i].pose.ToIsometry();
      }
      return Eigen::Isometry3d::Identity();
    };
    const Eigen::Isometry3d gt = find(*s1_, e.from_vertex).inverse() * find(*s2_, e.to_vertex);
    edge_errors.push_back((gt.translation() - e.T_from_to.translation).norm());
  }
  std::sort(edge_errors.begin(), edge_errors.end());
  if (!edge_errors.empty()) {
    std::printf("inter-session edges: median error %.3f m, max %.3f m; map session ATE %.3f m\n",
                edge_errors[edge_errors.size() / 2], edge_errors.back(), ate1);
  }
  // A look-alike place registered 3 m off the truth before the edge-consistency filter
  // (while the simulator's textures repeated every tile); no kept edge may be that far off.
  ASSERT_FALSE(edge_errors.empty());
  EXPECT_LT(edge_errors.back(), 0.3);
  std::printf("session 2 ATE: merged %.3f m, raw odometry (true alignment) %.3f m\n", ate, raw);
  EXPECT_LT(ate, 0.06);
  EXPECT_LT(ate, raw);
  EXPECT_LT(ate, ate1 + 0.03);  // as consistent with the truth as the map it joined
  // The map frame's origin, session 1's first vertex, stays where it was; the rest of
  // session 1 may be corrected by the new walk, but must not get worse.
  const std::string& id1 = s1_->session.header.id;
  const int64_t origin = s1_->session.header.vertices.front().id;
  EXPECT_EQ(r.state.poses.at({id1, origin}), state1_->poses.at({id1, origin}));
  const double ate1_before = Ate(*state1_, s1_->session.header, truth1);
  std::printf("session 1 ATE: %.3f m before the merge, %.3f m after\n", ate1_before, ate1);
  EXPECT_LT(ate1, ate1_before + 0.005);
}

TEST_F(MergeTest, SessionOfAnotherWorldEndsDisconnectedWithAReason) {
  client::SyntheticSessionOptions so;
  so.keyframes = 6;
  so.seed = 7;
  const Session other = client::MakeSyntheticSession(so);
  ASSERT_TRUE(store().PutSession(other, "digest-other").ok());
  auto r = merger_->Merge(store(), result2_->state, other.header.id);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_TRUE(r->accepted) << r->reason;
  EXPECT_EQ(r->session_state, SessionState::kDisconnected);
  EXPECT_FALSE(r->session_reason.empty());
  std::printf("disconnected: %s\n", r->session_reason.c_str());
  EXPECT_EQ(r->state.disconnected, std::set<std::string>{other.header.id});
  EXPECT_EQ(r->state.inter_session_edges.size(), result2_->state.inter_session_edges.size());
  for (const Vertex& v : other.header.vertices) {
    EXPECT_TRUE(r->state.poses.count({other.header.id, v.id}));
  }
}

TEST_F(MergeTest, MergeThatMovesEarlierSessionsIsRejectedAndStateUnchanged) {
  ASSERT_TRUE(result2_->accepted);
  client::SyntheticSessionOptions so;
  so.keyframes = 4;
  so.seed = 9;
  const Session other = client::MakeSyntheticSession(so);
  ASSERT_TRUE(store().PutSession(other, "digest-lever").ok());
  const MapState& before = result2_->state;
  const std::string& id1 = s1_->session.header.id;
  const std::string& id2 = s2_->session.header.id;
  const int64_t v1 = s1_->session.header.vertices.front().id;
  const int64_t v2 = s2_->session.header.vertices.front().id;
  // Two strong constraints on one new vertex that disagree by 2 m about where session 2 is.
  MergeOptions options;
  options.pose_graph.robust_inter_session = false;
  const InterSessionEdge to_map =
      MakeEdge(id1, v1, other.header.id, other.header.vertices.front().id, 1e6);
  InterSessionEdge lever = to_map;
  lever.from_session = id2;
  lever.from_vertex = v2;
  const Eigen::Isometry3d T_2_1 =
      before.poses.at({id2, v2}).ToIsometry().inverse() * before.poses.at({id1, v1}).ToIsometry();
  lever.T_from_to = Pose::FromIsometry(T_2_1 * Eigen::Translation3d(2.0, 0, 0));
  options.extra_edges = {to_map, lever};
  auto r = merger_->Merge(store(), before, other.header.id, options);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_FALSE(r->accepted);
  EXPECT_EQ(r->session_state, SessionState::kRejected);
  EXPECT_NE(r->reason.find("implausible"), std::string::npos) << r->reason;
  EXPECT_EQ(r->state, before);
  EXPECT_FALSE(merger_->Commit(*r).ok());
  EXPECT_EQ(merger_->indexed_sessions(), before.sessions);
}

TEST_F(MergeTest, FeaturesAreComputedOnceAndKept) {
  client::SyntheticSessionOptions so;
  so.keyframes = 3;
  so.seed = 5;
  const Session s = client::MakeSyntheticSession(so);
  ASSERT_TRUE(store().PutSession(s, "digest-features").ok());
  auto first = ComputeKeyframeFeatures(store(), s.header.id, vocabulary_);
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  EXPECT_EQ(first->orb_computed, 3);
  EXPECT_EQ(first->sift_computed, 3);
  EXPECT_EQ(first->bow_computed, 3);
  const int64_t v = s.header.vertices.front().id;
  auto sift = store().GetBlob(s.header.id, v, BlobKind::kSiftFeatures);
  ASSERT_TRUE(sift.ok());
  const std::string kept = **sift;
  auto second = ComputeKeyframeFeatures(store(), s.header.id, vocabulary_);
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(second->orb_computed + second->sift_computed + second->bow_computed, 0);
  EXPECT_EQ(second->orb_present, 3);
  EXPECT_EQ(second->bow_present, 3);
  EXPECT_EQ(**store().GetBlob(s.header.id, v, BlobKind::kSiftFeatures), kept);
}

// The daemon extracts features while an upload streams in (ExtractFeatureBlobs) and the
// merge then keeps them: they must be the blobs the merge would have computed itself.
TEST_F(MergeTest, FeaturesExtractedAtUploadAreTheOnesTheMergeComputes) {
  client::SyntheticSessionOptions so;
  so.keyframes = 2;
  so.seed = 61;
  const Session s = client::MakeSyntheticSession(so);
  ASSERT_TRUE(store().PutSession(s, "digest-upload-features").ok());
  const Keyframe& k = s.keyframes.front();
  auto at_upload = ExtractFeatureBlobs(k.color_png, FeatureOptions{}, "vertex 0");
  ASSERT_TRUE(at_upload.ok()) << at_upload.status().ToString();
  ASSERT_TRUE(ComputeKeyframeFeatures(store(), s.header.id, nullptr).ok());
  EXPECT_EQ(**store().GetBlob(s.header.id, k.vertex_id, BlobKind::kOrbFeatures), at_upload->orb);
  EXPECT_EQ(**store().GetBlob(s.header.id, k.vertex_id, BlobKind::kSiftFeatures), at_upload->sift);

  so.seed = 62;
  const Session t = client::MakeSyntheticSession(so);
  ASSERT_TRUE(store().PutSession(t, "digest-upload-features-2").ok());
  const Keyframe& first = t.keyframes.front();
  auto extracted = ExtractFeatureBlobs(first.color_png, FeatureOptions{}, "vertex 0");
  ASSERT_TRUE(extracted.ok());
  ASSERT_TRUE(PutFeatureBlobs(store(), t.header.id, first.vertex_id, *extracted).ok());
  auto merged = ComputeKeyframeFeatures(store(), t.header.id, nullptr);
  ASSERT_TRUE(merged.ok());
  EXPECT_EQ(merged->orb_present, 1);
  EXPECT_EQ(merged->sift_present, 1);
  EXPECT_EQ(merged->sift_computed, 1);

  auto broken = ExtractFeatureBlobs("not an image", FeatureOptions{}, "vertex 7");
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.status().message().find("vertex 7"), std::string::npos);
}

TEST_F(MergeTest, RebuildGivesTheSameCandidatesAsTheIncrementalIndex) {
  ASSERT_TRUE(result2_->accepted);
  MapMerger rebuilt;
  ASSERT_TRUE(rebuilt.Rebuild(store(), result2_->state, *vocabulary_).ok());
  EXPECT_EQ(rebuilt.indexed_sessions(), merger_->indexed_sessions());
  EXPECT_EQ(rebuilt.indexed_keyframes(), merger_->indexed_keyframes());
  int compared = 0;
  for (const auto* s : {s1_, s2_}) {
    for (size_t i = 0; i < s->session.header.vertices.size(); i += 4) {
      auto blob = store().GetBlob(s->session.header.id, s->session.header.vertices[i].id,
                                  BlobKind::kBowVector);
      ASSERT_TRUE(blob.ok());
      auto bow = recognition::DeserializeBowVector(**blob);
      ASSERT_TRUE(bow.ok());
      auto a = merger_->QueryCandidates(*bow, 5);
      auto b = rebuilt.QueryCandidates(*bow, 5);
      ASSERT_TRUE(a.ok() && b.ok());
      ASSERT_EQ(a->size(), b->size());
      ASSERT_FALSE(a->empty());
      for (size_t k = 0; k < a->size(); ++k) {
        EXPECT_EQ((*a)[k].session_id, (*b)[k].session_id);
        EXPECT_EQ((*a)[k].vertex_id, (*b)[k].vertex_id);
        EXPECT_FLOAT_EQ((*a)[k].score, (*b)[k].score);
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 4);
}

TEST_F(MergeTest, LaterSessionThatBridgesADisconnectedOneLinksIt) {
  ASSERT_TRUE(result2_->accepted);
  MapMerger merger;  // its own index: the shared one stays at two sessions
  ASSERT_TRUE(merger.Rebuild(store(), result2_->state, *vocabulary_).ok());
  client::SyntheticSessionOptions so;
  so.keyframes = 4;
  so.seed = 13;
  const Session lone = client::MakeSyntheticSession(so);
  so.seed = 14;
  const Session bridge = client::MakeSyntheticSession(so);
  ASSERT_TRUE(store().PutSession(lone, "digest-lone").ok());
  ASSERT_TRUE(store().PutSession(bridge, "digest-bridge").ok());
  auto r1 = merger.Merge(store(), result2_->state, lone.header.id);
  ASSERT_TRUE(r1.ok() && r1->accepted);
  ASSERT_EQ(r1->session_state, SessionState::kDisconnected);
  ASSERT_TRUE(merger.Commit(*r1).ok());
  // The bridge is tied to the map and to the lone session (manual constraints: the
  // synthetic room is another world, so registration alone finds neither).
  const std::string& map_id = s1_->session.header.id;
  const int64_t m0 = s1_->session.header.vertices.front().id;
  const int64_t l0 = lone.header.vertices.front().id;
  const int64_t b0 = bridge.header.vertices.front().id;
  MergeOptions options;
  const InterSessionEdge to_map = MakeEdge(map_id, m0, bridge.header.id, b0, 1e4);
  InterSessionEdge to_lone = to_map;
  to_lone.from_session = lone.header.id;
  to_lone.from_vertex = l0;
  options.extra_edges = {to_map, to_lone};
  auto r2 = merger.Merge(store(), r1->state, bridge.header.id, options);
  ASSERT_TRUE(r2.ok()) << r2.status().ToString();
  ASSERT_TRUE(r2->accepted) << r2->reason;
  EXPECT_EQ(r2->session_state, SessionState::kMerged) << r2->session_reason;
  EXPECT_TRUE(r2->state.disconnected.empty());
  EXPECT_EQ(r2->linked_sessions, std::vector<std::string>{lone.header.id});
  // The lone session was moved into the map frame where the constraints put it.
  const Pose& pm = r2->state.poses.at({map_id, m0});
  const Pose& pl = r2->state.poses.at({lone.header.id, l0});
  const Pose& pb = r2->state.poses.at({bridge.header.id, b0});
  EXPECT_LT((pl.translation - pm.translation).norm(), 0.02);
  EXPECT_LT((pb.translation - pm.translation).norm(), 0.02);
  EXPECT_LT(pl.rotation.angularDistance(pm.rotation), 0.02);
}

TEST_F(MergeTest, WorkersDoNotChangeTheMerge) {
  MapMerger merger;  // holds session 1 only, so session 2 can be merged again
  ASSERT_TRUE(merger.Rebuild(store(), *state1_, *vocabulary_).ok());
  MergeOptions one, three;
  one.workers = one.features.workers = 1;
  three.workers = three.features.workers = 3;
  auto a = merger.Merge(store(), *state1_, s2_->session.header.id, one);
  auto b = merger.Merge(store(), *state1_, s2_->session.header.id, three);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->state, b->state) << "the same edges and the same optimised poses";
  EXPECT_EQ(a->diagnostics.candidates_queried, b->diagnostics.candidates_queried);
  EXPECT_EQ(a->diagnostics.registrations_accepted, b->diagnostics.registrations_accepted);
  EXPECT_EQ(a->diagnostics.registration_failures, b->diagnostics.registration_failures);
  EXPECT_GT(a->diagnostics.edges_added, 0);
}

TEST_F(MergeTest, StoppingAtEnoughInliersRegistersLessAndStillLinks) {
  MapMerger merger;  // holds session 1 only, so session 2 can be merged again
  ASSERT_TRUE(merger.Rebuild(store(), *state1_, *vocabulary_).ok());
  MergeOptions every, early;
  every.enough_inliers = 0;  // register all top_k candidates of each keyframe
  auto a = merger.Merge(store(), *state1_, s2_->session.header.id, every);
  auto b = merger.Merge(store(), *state1_, s2_->session.header.id, early);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_TRUE(a->accepted && b->accepted) << a->reason << " / " << b->reason;
  EXPECT_LT(b->diagnostics.registrations_attempted, a->diagnostics.registrations_attempted);
  EXPECT_EQ(a->diagnostics.candidates_queried, b->diagnostics.candidates_queried);
  // A keyframe with an accepted candidate still gets an edge (which one may differ, and the
  // consistency filter may then keep a few more or fewer).
  EXPECT_GE(b->diagnostics.edges_added * 10, a->diagnostics.edges_added * 9);
  EXPECT_GE(b->diagnostics.edges_added, 3);
  const auto truth = testing::TruePositionsIn(*s1_, *s2_);
  const SessionHeader& h = s2_->session.header;
  EXPECT_LT(Ate(b->state, h, truth), Ate(a->state, h, truth) + 0.01);
}

TEST_F(MergeTest, MergeRefusesAStateTheIndexDoesNotHold) {
  ASSERT_TRUE(result2_->accepted);
  auto r = merger_->Merge(store(), *state1_, s2_->session.header.id);
  EXPECT_FALSE(r.ok());  // the index holds two sessions, the state one
}

// A map of one session "a" (vertices along x) and a new session "b" placed 1 m beside it:
// edges a:k -> b:k that all say "b is 1 m to the side" agree with each other.
struct ConsistencyCase {
  MapState previous;
  SessionHeader new_session;
  std::vector<InterSessionEdge> Edges(int count) const {
    std::vector<InterSessionEdge> edges;
    for (int k = 0; k < count; ++k) {
      InterSessionEdge e;
      e.from_session = "a";
      e.from_vertex = k;
      e.to_session = "b";
      e.to_vertex = k;
      e.T_from_to.translation = Eigen::Vector3d(0, 1, 0);
      e.inliers = 100;
      edges.push_back(e);
    }
    return edges;
  }
};

// `keyframes`: how many vertices session "b" has (all registrable in these tests).
ConsistencyCase MakeConsistencyCase(int keyframes = 5) {
  ConsistencyCase c;
  c.previous.sessions = {"a"};
  c.new_session.id = "b";
  for (int k = 0; k < std::max(keyframes, 5); ++k) {
    Pose p;
    p.translation = Eigen::Vector3d(k, 0, 0);
    c.previous.poses[{"a", k}] = p;
    if (k >= keyframes) continue;
    Vertex v;
    v.id = k;
    v.T_m_b = p;
    c.new_session.vertices.push_back(v);
  }
  return c;
}

TEST(EdgeConsistencyTest, APartReachedByTooFewAgreeingEdgesGetsNone) {
  const ConsistencyCase c = MakeConsistencyCase();
  EdgeConsistencyOptions options;  // min_support 3
  int dropped = 0;
  auto two = KeepConsistentEdges(c.Edges(2), c.previous, c.new_session, 5, options, &dropped);
  ASSERT_TRUE(two.ok()) << two.status().ToString();
  EXPECT_TRUE(two->empty()) << "two agreeing edges of a 5-keyframe session do not join the map";
  EXPECT_EQ(dropped, 2);
  auto three = KeepConsistentEdges(c.Edges(3), c.previous, c.new_session, 5, options, &dropped);
  ASSERT_TRUE(three.ok());
  EXPECT_EQ(three->size(), 3u);
  EXPECT_EQ(dropped, 0);
  options.min_support = 1;
  auto one = KeepConsistentEdges(c.Edges(1), c.previous, c.new_session, 5, options, &dropped);
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one->size(), 1u);
}

TEST(EdgeConsistencyTest, SupportNeededIsAllAShortSessionCanGiveWithAFloorOfTwo) {
  const EdgeConsistencyOptions options;  // min_support 3, short_session_support 2
  EXPECT_EQ(options.SupportNeeded(0), 2);
  EXPECT_EQ(options.SupportNeeded(1), 2) << "one registration alone never links a session";
  EXPECT_EQ(options.SupportNeeded(2), 2);
  // Sessions that can give min_support edges are judged as before the short-session rule.
  for (int keyframes : {3, 4, 10, 1000}) {
    EXPECT_EQ(options.SupportNeeded(keyframes), 3) << keyframes;
    EXPECT_EQ(&options.GateFor(keyframes), &options.gate) << keyframes;
  }
  EXPECT_EQ(&options.GateFor(2), &options.short_session_gate);
  EdgeConsistencyOptions lenient;
  lenient.min_support = 1;  // a smaller min_support is never raised to the floor
  EXPECT_EQ(lenient.SupportNeeded(1), 1);
  EXPECT_EQ(&lenient.GateFor(1), &lenient.gate);
}

TEST(EdgeConsistencyTest, ATwoKeyframeSessionMergesOnBothEdgesAgreeingWithinTheStricterGate) {
  const ConsistencyCase c = MakeConsistencyCase(2);
  const EdgeConsistencyOptions options;
  int dropped = 0;
  auto both = KeepConsistentEdges(c.Edges(2), c.previous, c.new_session, 2, options, &dropped);
  ASSERT_TRUE(both.ok()) << both.status().ToString();
  EXPECT_EQ(both->size(), 2u) << "both keyframes registered and agree: the session can link";
  EXPECT_EQ(dropped, 0);
  auto one = KeepConsistentEdges(c.Edges(1), c.previous, c.new_session, 2, options, &dropped);
  ASSERT_TRUE(one.ok());
  EXPECT_TRUE(one->empty()) << "one of its two keyframes registered: not enough";
  EXPECT_EQ(dropped, 1);
  // The second edge 0.3 m off the first: within the ordinary gate (0.5 m), which a session
  // with three edges would accept, but not within the short session's (0.15 m + 5 cm/m).
  std::vector<InterSessionEdge> apart = c.Edges(2);
  apart[1].T_from_to.translation.x() += 0.3;
  auto off = KeepConsistentEdges(apart, c.previous, c.new_session, 2, options, &dropped);
  ASSERT_TRUE(off.ok());
  EXPECT_TRUE(off->empty()) << "two edges 0.3 m apart do not link a two-keyframe session";
  EXPECT_EQ(dropped, 2);
  const ConsistencyCase five = MakeConsistencyCase(5);
  std::vector<InterSessionEdge> three = five.Edges(3);
  three[1].T_from_to.translation.x() += 0.3;
  auto ordinary = KeepConsistentEdges(three, five.previous, five.new_session, 5, options, &dropped);
  ASSERT_TRUE(ordinary.ok());
  EXPECT_EQ(ordinary->size(), 3u) << "the ordinary gate still admits 0.3 m";
}

}  // namespace
}  // namespace exomap::core::merge
