// The `exo` scenario (sim/scenarios/exo): five sessions, each covering another part of
// an office/lab floor with overlaps between them, merged one after another must end as one
// connected map that agrees with the ground truth. Rendered at 320x240 to stay quick.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/common/stopwatch.h"
#include "core/eval/trajectory_metrics.h"
#include "core/merge/map_merger.h"
#include "tests/core/merge/merge_test_world.h"
#include "sim/scenario.h"

namespace exomap::core::merge {
namespace {

namespace fs = std::filesystem;


// The true base pose in the world of a session's vertex.
Eigen::Isometry3d TruePose(const sim::SessionSimResult& s, int64_t vertex) {
  const auto& vertices = s.session.header.vertices;
  for (size_t i = 0; i < vertices.size(); ++i) {
    if (vertices[i].id == vertex) return s.ground_truth[i].pose.ToIsometry();
  }
  return Eigen::Isometry3d::Identity();
}

// Prints, per session, how many of its edges (inter-session and loops) are off the truth.
void PrintEdgeErrors(const MapState& state, const std::vector<std::string>& ids,
                     const std::vector<sim::SessionSimResult>& sessions) {
  auto index = [&](const std::string& id) {
    return static_cast<size_t>(std::find(ids.begin(), ids.end(), id) - ids.begin());
  };
  for (const InterSessionEdge& e : state.inter_session_edges) {
    const auto& a = sessions[index(e.from_session)];
    const auto& b = sessions[index(e.to_session)];
    const Eigen::Isometry3d gt = TruePose(a, e.from_vertex).inverse() * TruePose(b, e.to_vertex);
    const double err = (gt.translation() - e.T_from_to.translation).norm();
    if (err > 0.2) {
      std::printf("  wrong edge %zu/%lld -> %zu/%lld: %.2f m off, %d inliers\n",
                  index(e.from_session), static_cast<long long>(e.from_vertex),
                  index(e.to_session), static_cast<long long>(e.to_vertex), err, e.inliers);
    }
  }
}

TEST(ExoScenarioMergeTest, FiveSessionsMergeIntoOneConnectedMap) {
  const core::Stopwatch watch;
  auto spec = sim::LoadScenario(fs::path(EXOMAP_SOURCE_DIR) / "sim/scenarios/exo");
  ASSERT_TRUE(spec.ok()) << spec.status().ToString();
  ASSERT_EQ(spec->sessions.size(), 5u);
  auto world = sim::LoadWorldYaml(spec->world);
  ASSERT_TRUE(world.ok()) << world.status().ToString();
  auto renderer = sim::Renderer::Create(*world);
  ASSERT_TRUE(renderer.ok()) << renderer.status().ToString();
  auto store = testing::OpenTempStore("exo");
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  SessionStore& st = *(*store)->store;

  std::vector<sim::SessionSimResult> sessions;
  std::vector<std::string> ids;
  for (size_t i = 0; i < spec->sessions.size(); ++i) {  // as RunScenario, but 320x240
    auto walk = sim::LoadWalkYaml(spec->sessions[i].walk);
    ASSERT_TRUE(walk.ok()) << walk.status().ToString();
    sim::SessionSimOptions o;
    o.camera = sim::DefaultThighCamera(320, 240);
    if (spec->keyframe_distance) o.keyframe_distance = *spec->keyframe_distance;
    o.seed = 1000 + i;
    o.name = "exo " + spec->sessions[i].name;
    auto s = testing::SimulateAndStoreWith(*world, **renderer, *walk, o, &st);
    ASSERT_TRUE(s.ok()) << spec->sessions[i].name << ": " << s.status().ToString();
    ids.push_back(s->session.header.id);
    sessions.push_back(std::move(*s));
    ASSERT_TRUE(ComputeKeyframeFeatures(st, ids.back(), nullptr).ok());
  }
  const double simulation_s = watch.Seconds();
  recognition::VocabularyTrainingOptions vo;
  vo.k = 8;
  vo.levels = 3;
  auto vocabulary = TrainVocabularyFromSessions(st, ids, vo);
  ASSERT_TRUE(vocabulary.ok()) << vocabulary.status().ToString();
  MapMerger merger;
  ASSERT_TRUE(merger.Rebuild(st, MapState{}, *vocabulary).ok());

  MapState state;
  for (size_t i = 0; i < ids.size(); ++i) {
    auto r = merger.Merge(st, state, ids[i]);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    ASSERT_TRUE(r->accepted) << spec->sessions[i].name << ": " << r->reason;
    const MergeDiagnostics& d = r->diagnostics;
    std::printf("%s: %d keyframes, %d inter-session edges, %d loop edges, %.1f s\n",
                spec->sessions[i].name.c_str(), d.keyframes, d.edges_added, d.loop_edges_added,
                d.seconds.total);
    EXPECT_EQ(r->session_state, SessionState::kMerged)
        << spec->sessions[i].name << ": " << r->session_reason;
    ASSERT_TRUE(merger.Commit(*r).ok());
    state = r->state;
  }
  EXPECT_TRUE(state.disconnected.empty());
  PrintEdgeErrors(state, ids, sessions);

  // One SE(3) alignment of the whole map onto the world, as the paper evaluates.
  std::vector<Eigen::Vector3d> estimate, truth;
  std::vector<size_t> first_of(sessions.size() + 1, 0);
  for (size_t s = 0; s < sessions.size(); ++s) {
    first_of[s] = estimate.size();
    const auto& vertices = sessions[s].session.header.vertices;
    for (size_t i = 0; i < vertices.size(); ++i) {
      estimate.push_back(state.poses.at({ids[s], vertices[i].id}).translation);
      truth.push_back(sessions[s].ground_truth[i].pose.translation);
    }
  }
  first_of[sessions.size()] = estimate.size();
  auto alignment = AlignPoints(estimate, truth, /*with_scale=*/false);
  ASSERT_TRUE(alignment.ok()) << alignment.status().ToString();
  double total = 0;
  for (size_t s = 0; s < sessions.size(); ++s) {
    double sum = 0;
    for (size_t i = first_of[s]; i < first_of[s + 1]; ++i) {
      sum += (alignment->T_gt_est * estimate[i] - truth[i]).squaredNorm();
    }
    total += sum;
    const double ate = std::sqrt(sum / (first_of[s + 1] - first_of[s]));
    std::printf("%s ATE %.3f m\n", spec->sessions[s].name.c_str(), ate);
  }
  const double ate = std::sqrt(total / estimate.size());
  std::printf("whole map: %zu poses, ATE %.3f m; simulation %.0f s, total %.0f s\n",
              estimate.size(), ate, simulation_s, watch.Seconds());
  // 0.131 m when written. While the simulator's textures repeated every tile, look-alike
  // places metres apart registered and the map was 2.98 m off. A few registrations of small,
  // far regions (a wall seen through a door) are still tenths of a metre off.
  EXPECT_LT(ate, 0.5) << "the merged map is misplaced";
}

}  // namespace
}  // namespace exomap::core::merge
