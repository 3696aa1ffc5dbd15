#include "core/pose_graph/multi_session.h"

#include <gtest/gtest.h>

#include "tests/core/pose_graph/synthetic_graph.h"

namespace exomap::core {
namespace {

using testing::Compose;
using testing::MakeRectangleWalk;
using testing::Relative;
using testing::SyntheticGraph;
using testing::SyntheticOptions;

TEST(MultiSessionTest, FindsSessionsNotLinkedToTheMap) {
  // 0-1 linked, 2-3 linked to each other only, 4 alone.
  StatusOr<SessionConnectivity> c = FindConnectedSessions(5, {{1, 0}, {3, 2}});
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->disconnected, (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(c->connected, (std::vector<bool>{true, true, false, false, false}));
  EXPECT_EQ(c->part_anchor, (std::vector<int>{0, 0, 2, 2, 4}));

  // A later session 5 bridging 1 and 3 links 2 and 3 to the map; 4 stays disconnected.
  c = FindConnectedSessions(6, {{1, 0}, {3, 2}, {5, 1}, {5, 3}});
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->disconnected, (std::vector<int>{4}));
  EXPECT_EQ(c->part_anchor, (std::vector<int>{0, 0, 0, 0, 4, 0}));
}

TEST(MultiSessionTest, RejectsLinksOutOfRange) {
  EXPECT_EQ(FindConnectedSessions(2, {{0, 2}}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(FindConnectedSessions(0, {}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(FindConnectedSessions(2, {}, 3).status().code(), StatusCode::kInvalidArgument);
}

TEST(MultiSessionTest, SessionLinksIgnoresIntraSessionPairs) {
  const auto links = SessionLinks({{{0, 1}, {2, 5}}, {{1, 1}, {1, 4}}});
  EXPECT_EQ(links, (std::vector<std::pair<int, int>>{{0, 2}}));
}

TEST(MultiSessionTest, AnchoringKeepsEachPartFixedAndSolvable) {
  const SyntheticGraph walk = MakeRectangleWalk({});
  PoseGraph graph;
  for (int s : {0, 1, 2}) {
    ASSERT_TRUE(graph.AddSession(s, walk.vertices).ok());
    ASSERT_TRUE(graph.AddSessionEdges(s, walk.edges).ok());
  }
  // Only 0-1 are linked; 2 cannot be placed in the map.
  ASSERT_TRUE(graph
                  .AddEdge({0, 4}, {1, 4}, Pose(), testing::Information(0.02, 0.005),
                           EdgeKind::kInterSession)
                  .ok());
  StatusOr<SessionConnectivity> c = FindConnectedSessions(3, {{0, 1}});
  ASSERT_TRUE(c.ok());
  ASSERT_TRUE(AnchorParts(*c, PartGauge::kWholeSession, &graph).ok());
  StatusOr<PoseGraphResult> result = graph.Optimize({});
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_TRUE(result->auto_anchored.empty());
  EXPECT_EQ(graph.SessionVertices(0), walk.vertices);
  EXPECT_EQ(graph.SessionVertices(2), walk.vertices);  // its own anchor, untouched
  EXPECT_GT(result->displacement[1].max_translation, 0.0);
}

TEST(MultiSessionTest, AlignmentFromEdgePlacesTheNewSession) {
  Pose T_map_p;
  T_map_p.translation = {1, 2, 3};
  T_map_p.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  Pose T_p_q;
  T_p_q.translation = {0.5, 0, 0};
  T_p_q.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()));
  Pose T_s_q;
  T_s_q.translation = {-4, 1, 0};
  T_s_q.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitX()));
  const Pose T_map_s = AlignmentFromEdge(T_map_p, T_p_q, T_s_q);
  // q placed through the session alignment lands where the edge says.
  const Pose via_session = Compose(T_map_s, T_s_q);
  const Pose via_edge = Compose(T_map_p, T_p_q);
  EXPECT_LT((via_session.translation - via_edge.translation).norm(), 1e-12);
  EXPECT_LT(via_session.rotation.angularDistance(via_edge.rotation), 1e-12);
}

TEST(MultiSessionTest, WarmStartKeepsPreviousAndMapsNewVertices) {
  std::map<VertexKey, Pose> previous;
  Pose p;
  p.translation = {7, 7, 7};
  previous[{0, 1}] = p;
  Pose T_map_new;
  T_map_new.translation = {1, 0, 0};
  Vertex v;
  v.id = 3;
  v.T_m_b.translation = {0, 2, 0};
  const auto poses = WarmStartPoses(previous, 1, {v}, T_map_new);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses.at({0, 1}), p);
  EXPECT_LT((poses.at({1, 3}).translation - Eigen::Vector3d(1, 2, 0)).norm(), 1e-12);
}

TEST(MultiSessionTest, RejectsMergeThatMovesEarlierSessionImplausibly) {
  // Session 1 was merged before; new session 2 brings a grossly wrong edge to session 1
  // and, without a robust loss, drags it away. The displacement check must refuse it.
  const SyntheticGraph walk = MakeRectangleWalk({});
  PoseGraph graph;
  for (int s : {0, 1, 2}) {
    ASSERT_TRUE(graph.AddSession(s, walk.vertices).ok());
    ASSERT_TRUE(graph.AddSessionEdges(s, walk.edges).ok());
  }
  const Matrix6d info = testing::Information(0.02, 0.005);
  ASSERT_TRUE(graph.AddEdge({0, 4}, {1, 4}, Pose(), info, EdgeKind::kInterSession).ok());
  ASSERT_TRUE(graph.AddEdge({0, 60}, {1, 60}, Pose(), info, EdgeKind::kInterSession).ok());
  Pose wrong;
  wrong.translation = {6, 0, 0};  // far beyond a drift correction of the 78 m walk
  for (int64_t k : {10, 50, 90}) {
    ASSERT_TRUE(graph.AddEdge({1, k}, {2, k}, Pose(), info, EdgeKind::kInterSession).ok());
    ASSERT_TRUE(graph.AddEdge({0, k}, {2, k}, wrong, info, EdgeKind::kInterSession).ok());
  }
  ASSERT_TRUE(graph.SetSessionConstant(0).ok());
  PoseGraphOptions options;
  options.robust_inter_session = false;
  StatusOr<PoseGraphResult> result = graph.Optimize(options);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  Status check = CheckDisplacement(*result, {0, 1});
  EXPECT_EQ(check.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(check.message().find("session 1"), std::string::npos) << check.message();
  // The same merge is fine for session 0 alone (it is constant).
  EXPECT_TRUE(CheckDisplacement(*result, {0}).ok());
}

// Session 1 is the walk placed 1.5 m and 20 degrees off; edges to the constant session 0 say
// it lies exactly on it, so the optimisation moves the whole session back rigidly.
StatusOr<PoseGraphResult> MoveASessionRigidly(int laps) {
  SyntheticOptions o;
  o.laps = laps;
  const SyntheticGraph walk = MakeRectangleWalk(o);
  PoseGraph graph;
  Pose off;
  off.translation = {1.5, 0, 0};
  off.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitZ()));
  std::vector<Vertex> shifted = walk.vertices;
  for (Vertex& v : shifted) v.T_m_b = Compose(off, v.T_m_b);
  EXOMAP_RETURN_IF_ERROR(graph.AddSession(0, walk.vertices));
  EXOMAP_RETURN_IF_ERROR(graph.AddSessionEdges(0, walk.edges));
  EXOMAP_RETURN_IF_ERROR(graph.AddSession(1, shifted));
  EXOMAP_RETURN_IF_ERROR(graph.AddSessionEdges(1, walk.edges));
  for (size_t k = 0; k < walk.vertices.size(); k += 10) {
    const int64_t id = walk.vertices[k].id;
    EXOMAP_RETURN_IF_ERROR(graph.AddEdge({0, id}, {1, id}, Pose(), testing::Information(0.02, 0.005),
                                         EdgeKind::kInterSession));
  }
  EXOMAP_RETURN_IF_ERROR(graph.SetSessionConstant(0));
  return graph.Optimize({});
}

TEST(MultiSessionTest, ARigidReanchoringIsPlausibleAtAnySize) {
  StatusOr<PoseGraphResult> result = MoveASessionRigidly(1);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  const SessionDisplacement& d = result->displacement.at(1);
  EXPECT_GT(d.max_translation, 1.5);
  EXPECT_LT(d.max_deformation, 0.05) << "a rigid move leaves no deformation";
  EXPECT_LT(d.max_deformation_rotation, 0.01);
  EXPECT_NEAR(d.path_length, 26.0, 1.5);  // one lap of the 8 x 5 m rectangle
  // Judged as a map session it moved too far; as a part joining the map it is fine.
  const Status as_map_session = CheckDisplacement(*result, {1});
  EXPECT_EQ(as_map_session.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(as_map_session.message().find(" m walk"), std::string::npos)
      << "the message names the walk's length: " << as_map_session.message();
  EXPECT_TRUE(CheckDisplacement(*result, {1}, {}, /*reanchored=*/{1}).ok());
}

TEST(MultiSessionTest, TheLimitsGrowWithTheWalk) {
  SessionDisplacement d;
  d.max_translation = 0.8;
  d.max_rotation = 0.05;
  d.path_length = 5;  // 0.5 + 0.02 * 5 = 0.6 m allowed
  EXPECT_FALSE(MovedPlausibly(d, {}, false));
  d.path_length = 40;  // 0.5 + 0.02 * 40 = 1.3 m allowed
  EXPECT_TRUE(MovedPlausibly(d, {}, false));
  d.max_rotation = 0.5;  // 0.1 + 0.005 * 40 = 0.3 rad allowed
  EXPECT_FALSE(MovedPlausibly(d, {}, false));
}

TEST(MultiSessionTest, ABentSessionIsImplausibleEvenWhenReanchored) {
  SessionDisplacement d;
  d.max_translation = 5.0;  // rigidly far away: fine for a re-anchored part
  d.path_length = 20;
  d.max_deformation = 0.3;
  EXPECT_TRUE(MovedPlausibly(d, {}, true));
  d.max_deformation = 1.2;  // bent beyond 0.5 + 0.02 * 20 = 0.9 m
  EXPECT_FALSE(MovedPlausibly(d, {}, true));
}

}  // namespace
}  // namespace exomap::core
