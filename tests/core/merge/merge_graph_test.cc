// The map frame's gauge in a merge (MergeOptions::gauge): a first walk that drifted is
// corrected by the loop closures of a later, better walk of the same places when only its
// first vertex holds the map frame, while that vertex (the anchor) stays where it was.
#include "core/merge/merge_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "tests/core/pose_graph/synthetic_graph.h"

namespace exomap::core::merge {
namespace {

using testing::Compose;
using testing::Information;
using testing::Relative;

constexpr int kVertices = 40;

// A walk around an 8 x 5 m rectangle (one lap), as true base poses.
std::vector<Pose> TrueWalk() {
  testing::SyntheticOptions o;
  o.laps = 1;
  o.vertices_per_lap = kVertices;
  std::vector<Pose> truth;
  for (int k = 0; k < kVertices; ++k) truth.push_back(testing::RectangleWalkPose(o, k));
  return truth;
}

// A session walking `truth` whose odometry turns `yaw_bias` rad too far on every edge, with
// `sigma_t`, `sigma_r` as its edges' information; its uploaded poses chain that odometry
// from truth[0] (the first session's own frame is then the world).
SessionHeader DriftingSession(const std::string& id, const std::vector<Pose>& truth,
                              double yaw_bias, double sigma_t, double sigma_r) {
  SessionHeader header;
  header.id = id;
  Pose bias;
  bias.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_bias, Eigen::Vector3d::UnitZ()));
  Pose dead_reckoned = truth[0];
  for (int k = 0; k < static_cast<int>(truth.size()); ++k) {
    if (k > 0) {
      Edge edge;
      edge.from = k - 1;
      edge.to = k;
      edge.T_from_to = Compose(Relative(truth[k - 1], truth[k]), bias);
      edge.information = Information(sigma_t, sigma_r);
      edge.kind = EdgeKind::kOdometry;
      header.edges.push_back(edge);
      dead_reckoned = Compose(dead_reckoned, edge.T_from_to);
    }
    Vertex vertex;
    vertex.id = k;
    vertex.timestamp = k;
    vertex.T_m_b = dead_reckoned;
    header.vertices.push_back(vertex);
  }
  return header;
}

// Session 0 ("first") has drifted half a metre by its far end; session 1 ("second") walks
// the same places with good odometry and closes a loop to session 0 at every fourth vertex.
struct TwoWalks {
  std::vector<Pose> truth = TrueWalk();
  std::map<std::string, SessionHeader> headers;
  MapState previous;  // the map after merging session 0 alone
  std::vector<InterSessionEdge> closures;

  TwoWalks() {
    headers["first"] = DriftingSession("first", truth, 0.004, 0.02, 0.005);
    headers["second"] = DriftingSession("second", truth, 0.0, 0.005, 0.001);
    previous.version = 1;
    previous.sessions = {"first"};
    for (const Vertex& v : headers["first"].vertices) previous.poses[{"first", v.id}] = v.T_m_b;
    for (int k = 0; k < kVertices; k += 4) {
      InterSessionEdge e;
      e.from_session = "first";
      e.from_vertex = k;
      e.to_session = "second";
      e.to_vertex = k;
      e.T_from_to = Pose();  // the same place: the true relative pose is the identity
      e.information = Information(0.02, 0.005);
      e.inliers = 100;
      closures.push_back(e);
    }
  }

  // How far session 0's vertex `id` is from the truth in `poses`.
  double ErrorOfFirst(const std::map<MapVertexKey, Pose>& poses, int64_t id) const {
    return (poses.at({"first", id}).translation - truth[id].translation).norm();
  }

  StatusOr<GraphOutcome> Merge(PartGauge gauge) const {
    MergeOptions options;
    options.gauge = gauge;
    return OptimiseMergedGraph({"first", "second"}, headers, previous, closures, options);
  }
};

TEST(MergeGraphTest, LaterLoopClosuresCorrectTheFirstWalkHeldByItsFirstVertex) {
  const TwoWalks walks;
  const int64_t far_end = kVertices / 2;  // the far corner of the rectangle
  const double drift = walks.ErrorOfFirst(walks.previous.poses, far_end);
  ASSERT_GT(drift, 0.3) << "the first walk must have drifted for the test to mean anything";

  StatusOr<GraphOutcome> outcome = walks.Merge(PartGauge::kFirstVertex);
  ASSERT_TRUE(outcome.ok()) << outcome.status().ToString();
  ASSERT_TRUE(outcome->accepted) << outcome->reason;
  EXPECT_LT(walks.ErrorOfFirst(outcome->poses, far_end), 0.3 * drift)
      << "the second walk's loop closures must pull the first walk's far end toward the truth";

  MapState next = walks.previous;
  next.version = 2;
  next.sessions.push_back("second");
  next.poses = outcome->poses;
  const MapFrameShift shift = MeasureMapFrameShift(walks.previous, next);
  std::printf("far end %.3f m off before, %.3f m after; anchor moved %.4f m\n", drift,
              walks.ErrorOfFirst(outcome->poses, far_end), shift.anchor_m);
  EXPECT_LT(shift.anchor_m, 0.02) << "the map frame must stay where the first walk began";
  EXPECT_LT(shift.anchor_rad, 0.001);
  EXPECT_GT(shift.rigid_m, 0.0) << "the corrected first walk moved as a whole too";
}

TEST(MergeGraphTest, HeldWholeTheFirstWalkKeepsItsDrift) {
  const TwoWalks walks;
  const int64_t far_end = kVertices / 2;
  StatusOr<GraphOutcome> outcome = walks.Merge(PartGauge::kWholeSession);
  ASSERT_TRUE(outcome.ok()) << outcome.status().ToString();
  ASSERT_TRUE(outcome->accepted) << outcome->reason;
  EXPECT_DOUBLE_EQ(walks.ErrorOfFirst(outcome->poses, far_end),
                   walks.ErrorOfFirst(walks.previous.poses, far_end));
  MapState next = walks.previous;
  next.sessions.push_back("second");
  next.poses = outcome->poses;
  const MapFrameShift shift = MeasureMapFrameShift(walks.previous, next);
  EXPECT_EQ(shift.anchor_m, 0.0);
  EXPECT_LT(shift.rigid_m, 1e-9);
}

// Three walks: "first" drifted, "second" (merged after it, linked to it near the start) and
// the new "third", which closes loops to "first" only. With a window of one session "first"
// is outside it: held, unless reached_sessions lets the sessions the new edges reach move.
StatusOr<GraphOutcome> MergeThirdWalk(int reached_sessions, TwoWalks* walks) {
  walks->headers["third"] = walks->headers["second"];
  walks->headers["third"].id = "third";
  for (const Vertex& v : walks->headers["second"].vertices) {
    walks->previous.poses[{"second", v.id}] = v.T_m_b;
  }
  walks->previous.sessions.push_back("second");
  InterSessionEdge link = walks->closures.front();
  walks->previous.inter_session_edges.push_back(link);
  for (InterSessionEdge& e : walks->closures) e.to_session = "third";
  MergeOptions options;
  options.active_sessions = 1;
  options.reached_sessions = reached_sessions;
  return OptimiseMergedGraph({"first", "second", "third"}, walks->headers, walks->previous,
                             walks->closures, options);
}

TEST(MergeGraphTest, ReachedSessionsOutsideTheWindowMoveOnlyWhenAllowed) {
  const int64_t far_end = kVertices / 2;
  TwoWalks held, reached;
  StatusOr<GraphOutcome> without = MergeThirdWalk(0, &held);
  StatusOr<GraphOutcome> with = MergeThirdWalk(1, &reached);
  ASSERT_TRUE(without.ok() && with.ok());
  ASSERT_TRUE(without->accepted && with->accepted) << without->reason << with->reason;
  const double drift = held.ErrorOfFirst(held.previous.poses, far_end);
  EXPECT_DOUBLE_EQ(held.ErrorOfFirst(without->poses, far_end), drift);
  EXPECT_LT(reached.ErrorOfFirst(with->poses, far_end), 0.3 * drift);
}

TEST(MergeGraphTest, MapFrameShiftIsZeroBeforeAnyMergeAndFollowsTheAnchor) {
  EXPECT_EQ(MeasureMapFrameShift(MapState{}, MapState{}).anchor_m, 0.0);
  const TwoWalks walks;
  MapState moved = walks.previous;
  Pose offset;
  offset.translation = {0.03, 0.04, 0};  // the whole first walk 5 cm over
  for (auto& [key, pose] : moved.poses) pose = Compose(offset, pose);
  const MapFrameShift shift = MeasureMapFrameShift(walks.previous, moved);
  EXPECT_NEAR(shift.anchor_m, 0.05, 1e-9);
  EXPECT_NEAR(shift.rigid_m, 0.05, 1e-9);
  EXPECT_NEAR(shift.rigid_rad, 0.0, 1e-9);
}

}  // namespace
}  // namespace exomap::core::merge
