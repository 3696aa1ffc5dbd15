#include "sim/scenario.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "client/bundle/bundle.h"
#include "core/io/ply.h"
#include "sim/changes.h"
#include "tests/sim/sim_test_world.h"
#include "tests/temp_dir.h"

namespace exomap::sim {
namespace {

namespace fs = std::filesystem;

void Write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::trunc) << text;
}

// A two-session scenario in the test world; the crate moves between the sessions.
fs::path MakeScenario() {
  const fs::path d = exomap::testing::ScratchDir("scenario") / "tiny";
  fs::create_directories(d);
  Write(d / "world.yaml", testing::TestWorldYaml());
  Write(d / "walk1.yaml", "start_time: 10\nwaypoints: [[1.0, 1.0], [3.5, 1.9], [5.2, 2.0]]\n");
  Write(d / "walk2.yaml", "start_time: 500\nwaypoints: [[5.2, 2.0], [2.0, 2.0]]\n");
  Write(d / "move.yaml", "changes:\n  - {op: move, name: crate, position: [1.5, 3.5, 0]}\n");
  Write(d / "scenario.yaml", R"(world: world.yaml
sessions:
  - {name: first, walk: walk1.yaml, day: 1, area: 1}
  - {name: second, walk: walk2.yaml, changes: move.yaml, day: 2, area: 1}
query: {start: [1.0, 1.0, 0], goal: [5.2, 2.0, 90]}
options: {width: 80, height: 60, ground_truth_spacing: 0.03}
)");
  return d;
}

TEST(Scenario, WritesBundlesScenarioJsonAndChanges) {
  const fs::path dir = MakeScenario();
  auto spec = LoadScenario(dir);
  ASSERT_TRUE(spec.ok()) << spec.status().ToString();
  const fs::path out = dir.parent_path() / "out";
  auto run = RunScenario(*spec, 7, out);
  ASSERT_TRUE(run.ok()) << run.status().ToString();

  std::ifstream f(out / "scenario.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  ASSERT_EQ(j["sessions"].size(), 2u);
  EXPECT_EQ(j["sessions"][0]["dir"], "first");
  EXPECT_EQ(j["sessions"][1]["day"], 2);
  for (const auto& s : j["sessions"]) {
    auto header = client::ReadBundleHeader(out / s["dir"].get<std::string>());
    ASSERT_TRUE(header.ok()) << header.status().ToString();
    EXPECT_EQ(header->id, s["id"].get<std::string>());
  }
  EXPECT_NE(j["sessions"][0]["id"], j["sessions"][1]["id"]);

  // The query lands where the walk is: the first session's map frame starts at its first
  // pose, so the start (the first waypoint) is near the origin and the goal, the first
  // walk's last waypoint, near its last estimated vertex (drift is a few percent).
  const auto start = j["query"]["start"], goal = j["query"]["goal"];
  EXPECT_LT(std::hypot(start[0].get<double>(), start[1].get<double>()), 0.1);
  auto h1 = client::ReadBundleHeader(out / "first");
  const auto& last = h1->vertices.back().T_m_b.translation;
  EXPECT_LT(std::hypot(goal[0].get<double>() - last.x(), goal[1].get<double>() - last.y()), 0.4);

  // changes.ply of the second session: the crate's old place removed, new place added.
  auto c = core::ReadPly(out / "second" / "ground_truth" / "changes.ply");
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  ASSERT_EQ(c->labels.size(), c->points.size());
  int added = 0, removed = 0;
  for (size_t i = 0; i < c->points.size(); ++i) {
    const Eigen::Vector2f xy = c->points[i].head<2>();
    if (c->labels[i] == kChangeAdded) {
      ++added;
      EXPECT_LT((xy - Eigen::Vector2f(1.5f, 3.5f)).norm(), 0.36f);
    } else if (c->labels[i] == kChangeRemoved) {
      ++removed;
      EXPECT_LT((xy - Eigen::Vector2f(4.5f, 1.0f)).norm(), 0.36f);
    } else {
      ADD_FAILURE() << "unexpected label " << c->labels[i];
    }
  }
  EXPECT_GT(added, 100);
  EXPECT_GT(removed, 100);
  auto c1 = core::ReadPly(out / "first" / "ground_truth" / "changes.ply");
  ASSERT_TRUE(c1.ok()) << c1.status().ToString();
  EXPECT_TRUE(c1->points.empty());
  fs::remove_all(dir.parent_path());
}

TEST(Scenario, GivenTrajectoryIsFollowedAsGivenWithItsEstimateAsOdometry) {
  const fs::path d = exomap::testing::ScratchDir("tum");
  // A straight 3 m line at 1.2 m height, and a "drifting estimate" 10 % too long.
  Trajectory truth, est;
  for (int i = 0; i <= 30; ++i) {
    StampedPose p;
    p.t = 100 + 0.1 * i;
    p.pose.translation = Eigen::Vector3d(0.1 * i, 0, 0);
    truth.push_back(p);
    p.pose.translation *= 1.1;
    est.push_back(p);
  }
  ASSERT_TRUE(core::WriteTumFile(d / "truth.txt", truth).ok());
  ASSERT_TRUE(core::WriteTumFile(d / "est.txt", est).ok());
  Write(d / "walk.yaml",
        "trajectory: truth.txt\nestimate: est.txt\n"
        "transform: {translation: [1.0, 2.0, 1.2], yaw_deg: 0}\n");
  auto walk = LoadWalkYaml(d / "walk.yaml");
  ASSERT_TRUE(walk.ok()) << walk.status().ToString();
  WalkRunOptions o;
  o.session.camera = DefaultThighCamera(40, 30);
  o.ground_truth.spacing = 0.05;
  const World w = testing::TestWorld();
  auto r = RunWalk(w, w, *walk, o, d / "bundle");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  // Vertices every 0.3-0.4 m along the given line, placed by the transform, no gait added.
  ASSERT_GE(r->ground_truth.size(), 7u);
  for (const auto& g : r->ground_truth) {
    EXPECT_NEAR(g.pose.translation.y(), 2.0, 1e-9);
    EXPECT_NEAR(g.pose.translation.z(), 1.2, 1e-9);
  }
  // Odometry from the estimate: the session's own path is 10 % longer than the truth.
  const auto& v = r->session.header.vertices;
  const double est_len = (v.back().T_m_b.translation - v.front().T_m_b.translation).norm();
  const double true_len =
      (r->ground_truth.back().pose.translation - r->ground_truth.front().pose.translation).norm();
  EXPECT_NEAR(est_len / true_len, 1.1, 1e-6);
  fs::remove_all(d);
}

TEST(Scenario, MissingScenarioSaysWhere) {
  auto spec = LoadScenario("/nonexistent/scenario-dir");
  ASSERT_FALSE(spec.ok());
  EXPECT_NE(spec.status().message().find("/nonexistent/scenario-dir"), std::string::npos);
}

}  // namespace
}  // namespace exomap::sim
