#include "core/pose_graph/pose_graph.h"

#include <gtest/gtest.h>

#include "tests/core/pose_graph/synthetic_graph.h"

namespace exomap::core {
namespace {

using testing::Compose;
using testing::CorruptLoopEdges;
using testing::LoopError;
using testing::MakeRectangleWalk;
using testing::PoseFromTangent;
using testing::Relative;
using testing::SyntheticGraph;
using testing::SyntheticOptions;
using testing::TranslationRmse;

// Optimises one synthetic session with its first vertex fixed; returns the optimised vertices.
std::vector<Vertex> SolveSingle(const SyntheticGraph& graph, const std::vector<Edge>& edges,
                                bool robust, PoseGraphResult* result = nullptr) {
  PoseGraph pose_graph;
  EXPECT_TRUE(pose_graph.AddSession(0, graph.vertices).ok());
  EXPECT_TRUE(pose_graph.AddSessionEdges(0, edges).ok());
  EXPECT_TRUE(pose_graph.SetConstant({0, 0}).ok());
  PoseGraphOptions options;
  options.robust_loop = robust;
  StatusOr<PoseGraphResult> solved = pose_graph.Optimize(options);
  EXPECT_TRUE(solved.ok()) << solved.status().ToString();
  if (result != nullptr && solved.ok()) *result = *solved;
  return pose_graph.SessionVertices(0);
}

TEST(PoseGraphTest, LoopsMakeRevisitsAgree) {
  SyntheticOptions o;
  o.sigma_r = 0.01;  // a visibly drifting heading
  const SyntheticGraph graph = MakeRectangleWalk(o);
  const double before = LoopError(graph.vertices, graph.edges, graph.truth);
  PoseGraphResult result;
  const std::vector<Vertex> solved = SolveSingle(graph, graph.edges, false, &result);
  const double after = LoopError(solved, graph.edges, graph.truth);
  EXPECT_EQ(result.termination, PoseGraphTermination::kConvergence) << result.message;
  EXPECT_LT(result.final_cost, 0.1 * result.initial_cost);
  EXPECT_GT(before, 0.3) << "the synthetic odometry should drift";
  EXPECT_LT(after, 0.05) << "before: " << before;
}

TEST(PoseGraphTest, CauchyLossSurvivesTenPercentWrongLoops) {
  SyntheticOptions o;
  o.laps = 4;
  o.sigma_r = 0.01;
  const SyntheticGraph graph = MakeRectangleWalk(o);
  const std::vector<Vertex> clean = SolveSingle(graph, graph.edges, false);
  std::vector<Edge> corrupted = graph.edges;
  ASSERT_GT(CorruptLoopEdges(&corrupted, 0.10, 7), 10);
  // Distance from the outlier-free optimum (both anchored at vertex 0).
  const double robust = TranslationRmse(SolveSingle(graph, corrupted, true), clean);
  const double plain = TranslationRmse(SolveSingle(graph, corrupted, false), clean);
  EXPECT_LT(robust, 0.03) << "plain " << plain;
  EXPECT_GT(plain, 5.0 * robust) << "without the robust loss the outliers should hurt";
  EXPECT_GT(plain, 0.1);
}

TEST(PoseGraphTest, ConstantSessionStaysBitIdentical) {
  const SyntheticGraph a = MakeRectangleWalk({});
  SyntheticOptions ob;
  ob.seed = 2;
  const SyntheticGraph b = MakeRectangleWalk(ob);
  PoseGraph graph;
  ASSERT_TRUE(graph.AddSession(0, a.vertices).ok());
  ASSERT_TRUE(graph.AddSessionEdges(0, a.edges).ok());
  ASSERT_TRUE(graph.AddSession(1, b.vertices).ok());
  ASSERT_TRUE(graph.AddSessionEdges(1, b.edges).ok());
  // Both walks are the same floor: vertex k of A and of B are at the same true place.
  for (int64_t k : {5, 30, 70}) {
    ASSERT_TRUE(graph
                    .AddEdge({0, k}, {1, k}, Pose(), testing::Information(0.02, 0.005),
                             EdgeKind::kInterSession)
                    .ok());
  }
  ASSERT_TRUE(graph.SetSessionConstant(0).ok());
  StatusOr<PoseGraphResult> result = graph.Optimize({});
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_EQ(graph.SessionVertices(0), a.vertices);
  ASSERT_EQ(result->displacement.size(), 2u);
  EXPECT_EQ(result->displacement[0].max_translation, 0.0);
  EXPECT_GT(result->displacement[1].max_translation, 0.01);
  EXPECT_TRUE(result->auto_anchored.empty());
}

TEST(PoseGraphTest, WarmStartedConstantSessionStaysBitIdentical) {
  // A merge warm-starts every session from the previous solution; one held constant must
  // come back with those poses bit for bit (the map layers compare them to the last bit).
  const SyntheticGraph a = MakeRectangleWalk({});
  PoseGraph graph;
  ASSERT_TRUE(graph.AddSession(0, a.vertices).ok());
  ASSERT_TRUE(graph.AddSessionEdges(0, a.edges).ok());
  std::map<VertexKey, Pose> previous;
  for (const Vertex& v : a.vertices) {
    Pose p = v.T_m_b;
    const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 3).normalized();
    p.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * v.id + 0.3, axis));
    p.translation += Eigen::Vector3d(0.1, -0.2, 0.3);
    previous[{0, v.id}] = p;
  }
  ASSERT_EQ(graph.SetPoses(previous), static_cast<int>(a.vertices.size()));
  ASSERT_TRUE(graph.SetSessionConstant(0).ok());
  ASSERT_TRUE(graph.Optimize({}).ok());
  EXPECT_EQ(graph.Poses(), previous);
}

TEST(PoseGraphTest, TwoSessionMergeAlignsWrongInitialOffset) {
  SyntheticOptions oa;
  oa.sigma_t = 0;  // exact odometry: the merge alone decides B's placement
  oa.sigma_r = 0;
  oa.laps = 1;
  const SyntheticGraph a = MakeRectangleWalk(oa);
  // B walks the same floor in its own frame, whose true pose in the map frame is T_map_b.
  Pose T_map_b;
  T_map_b.translation = Eigen::Vector3d(2.0, -1.0, 0.1);
  T_map_b.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()));
  SyntheticOptions ob = oa;
  ob.lap_shift = 0;
  ob.origin = Relative(T_map_b, Pose());  // B's walk starts elsewhere in its own frame
  const SyntheticGraph b = MakeRectangleWalk(ob);

  // A wrong initial alignment: 1.5 m and 20 degrees off.
  Eigen::Matrix<double, 6, 1> error;
  error << 1.0, 1.0, 0.5, 0.0, 0.0, 0.35;
  const Pose wrong = Compose(T_map_b, PoseFromTangent(error));
  PoseGraph graph;
  ASSERT_TRUE(graph.AddSession(0, a.vertices).ok());
  ASSERT_TRUE(graph.AddSessionEdges(0, a.edges).ok());
  ASSERT_TRUE(graph.AddSession(1, b.vertices, wrong).ok());
  ASSERT_TRUE(graph.AddSessionEdges(1, b.edges).ok());
  for (int64_t k : {3, 25}) {  // two inter-session edges, exact
    const Pose T_map_q = Compose(T_map_b, b.truth[k]);
    ASSERT_TRUE(graph
                    .AddEdge({0, k}, {1, k}, Relative(a.truth[k], T_map_q),
                             testing::Information(0.01, 0.002), EdgeKind::kInterSession)
                    .ok());
  }
  ASSERT_TRUE(graph.SetSessionConstant(0).ok());
  StatusOr<PoseGraphResult> result = graph.Optimize({});
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  double worst = 0;
  for (const Vertex& v : graph.SessionVertices(1)) {
    const Pose expected = Compose(T_map_b, b.truth[v.id]);
    worst = std::max(worst, (v.T_m_b.translation - expected.translation).norm());
  }
  EXPECT_LT(worst, 1e-3) << "session B is not aligned with A";
}

TEST(PoseGraphTest, UnanchoredPartGetsItsOwnFixedVertex) {
  const SyntheticGraph a = MakeRectangleWalk({});
  PoseGraph graph;
  ASSERT_TRUE(graph.AddSession(0, a.vertices).ok());
  ASSERT_TRUE(graph.AddSessionEdges(0, a.edges).ok());
  ASSERT_TRUE(graph.AddSession(3, a.vertices).ok());  // a disconnected copy
  ASSERT_TRUE(graph.AddSessionEdges(3, a.edges).ok());
  ASSERT_TRUE(graph.SetSessionConstant(0).ok());
  StatusOr<PoseGraphResult> result = graph.Optimize({});
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  ASSERT_EQ(result->auto_anchored.size(), 1u);
  EXPECT_EQ(result->auto_anchored[0], (VertexKey{3, 0}));
  EXPECT_EQ(*graph.GetPose({3, 0}), a.vertices[0].T_m_b);
  // The copy was solved exactly like session 0 would be with its first vertex fixed.
  PoseGraph alone;
  ASSERT_TRUE(alone.AddSession(0, a.vertices).ok());
  ASSERT_TRUE(alone.AddSessionEdges(0, a.edges).ok());
  ASSERT_TRUE(alone.SetConstant({0, 0}).ok());
  ASSERT_TRUE(alone.Optimize({}).ok());
  EXPECT_LT(TranslationRmse(graph.SessionVertices(3), alone.SessionVertices(0)), 1e-4);
  EXPECT_LT(LoopError(graph.SessionVertices(3), a.edges, a.truth),
            0.5 * LoopError(a.vertices, a.edges, a.truth));
}

TEST(PoseGraphTest, WarmStartNeedsFewerIterations) {
  const SyntheticGraph a = MakeRectangleWalk({});
  PoseGraph cold;
  ASSERT_TRUE(cold.AddSession(0, a.vertices).ok());
  ASSERT_TRUE(cold.AddSessionEdges(0, a.edges).ok());
  ASSERT_TRUE(cold.SetConstant({0, 0}).ok());
  StatusOr<PoseGraphResult> first = cold.Optimize({});
  ASSERT_TRUE(first.ok());
  PoseGraph warm;
  ASSERT_TRUE(warm.AddSession(0, a.vertices).ok());
  ASSERT_TRUE(warm.AddSessionEdges(0, a.edges).ok());
  ASSERT_TRUE(warm.SetConstant({0, 0}).ok());
  EXPECT_EQ(warm.SetPoses(cold.Poses()), static_cast<int>(a.vertices.size()));
  StatusOr<PoseGraphResult> again = warm.Optimize({});
  ASSERT_TRUE(again.ok());
  EXPECT_LT(again->iterations, first->iterations);
  EXPECT_NEAR(again->final_cost, first->final_cost, 1e-3 * first->final_cost + 1e-9);
  EXPECT_NEAR(again->initial_cost, first->final_cost, 1e-6 * first->final_cost + 1e-9);
}

TEST(PoseGraphTest, RejectsBadInputWithReasons) {
  PoseGraph graph;
  ASSERT_TRUE(graph.AddVertex({0, 1}, Pose()).ok());
  ASSERT_TRUE(graph.AddVertex({0, 2}, Pose()).ok());
  EXPECT_EQ(graph.AddVertex({0, 1}, Pose()).code(), StatusCode::kAlreadyExists);
  Pose nan_pose;
  nan_pose.translation.x() = std::nan("");
  EXPECT_EQ(graph.AddVertex({0, 3}, nan_pose).code(), StatusCode::kInvalidArgument);
  const Matrix6d info = Matrix6d::Identity();
  EXPECT_EQ(graph.AddEdge({0, 1}, {0, 9}, Pose(), info, EdgeKind::kLoop).code(),
            StatusCode::kNotFound);
  EXPECT_EQ(graph.AddEdge({0, 1}, {0, 1}, Pose(), info, EdgeKind::kLoop).code(),
            StatusCode::kInvalidArgument);
  Matrix6d singular = info;
  singular(5, 5) = 0;
  Status bad = graph.AddEdge({0, 1}, {0, 2}, Pose(), singular, EdgeKind::kLoop);
  EXPECT_EQ(bad.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.message().find("positive definite"), std::string::npos) << bad.message();
  Matrix6d asymmetric = info;
  asymmetric(0, 1) = 0.5;
  EXPECT_EQ(graph.AddEdge({0, 1}, {0, 2}, Pose(), asymmetric, EdgeKind::kLoop).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(graph.SetSessionConstant(4).code(), StatusCode::kNotFound);
  PoseGraphOptions options;
  options.num_threads = 8;
  EXPECT_EQ(graph.Optimize(options).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(graph.num_edges(), 0);
}

}  // namespace
}  // namespace exomap::core
