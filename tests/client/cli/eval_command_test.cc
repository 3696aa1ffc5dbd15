#include "client/cli/eval_command.h"
#include "client/cli/session_output.h"

#include <octomap/OcTree.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "core/change/change_detection.h"
#include "core/io/ply.h"

namespace exomap::client {
namespace {

// Writes a small TUM file: a square walk of 1 m sides at 0.1 m steps, shifted by `dx`.
std::string WriteSquare(const std::string& name, double t0, double dx) {
  const auto path = std::filesystem::temp_directory_path() /
                    (name + "_" + std::to_string(getpid()) + ".txt");
  std::ofstream out(path);
  out << "# t tx ty tz qx qy qz qw\n";
  for (int i = 0; i < 80; ++i) {
    const int side = i / 20, k = i % 20;
    const double s = 0.1 * k;
    const double x[] = {s, 2, 2 - s, 0}, y[] = {0, s, 2, 2 - s};
    out << t0 + 0.1 * i << " " << x[side] + dx << " " << y[side] << " 0.3 0 0 0 1\n";
  }
  return path.string();
}

TEST(EvalCommandTest, JsonReportsAteAndRpeOfAShiftedCopy) {
  const std::string gt = WriteSquare("gt", 5.0, 0.0);
  const std::string est = WriteSquare("est", 5.0, 3.0);  // same walk, another origin
  EvalTrajectoryArgs args;
  args.est = {est};
  args.gt = {gt};
  args.json = true;
  std::ostringstream out, err;
  EXPECT_EQ(RunEvalTrajectory(args, out, err), 0) << err.str();
  const auto j = nlohmann::json::parse(out.str());
  EXPECT_EQ(j["pairs"], 80);
  EXPECT_LT(j["ate_rmse"].get<double>(), 1e-9);
  EXPECT_LT(j["rpe_rmse"].get<double>(), 1e-9);
  EXPECT_NEAR(j["alignment"]["translation"][0].get<double>(), -3.0, 1e-9);

  args.align = "none";
  std::ostringstream raw;
  EXPECT_EQ(RunEvalTrajectory(args, raw, err), 0);
  EXPECT_NEAR(nlohmann::json::parse(raw.str())["ate_rmse"].get<double>(), 3.0, 1e-9);
  std::filesystem::remove(gt);
  std::filesystem::remove(est);
}

TEST(EvalCommandTest, MissingFileAndDisjointTimesExitWithOneAndAMessage) {
  const std::string gt = WriteSquare("gt2", 5.0, 0.0);
  const std::string late = WriteSquare("late", 500.0, 0.0);
  EvalTrajectoryArgs args;
  args.est = {"/nonexistent/est.txt"};
  args.gt = {gt};
  std::ostringstream out, err;
  EXPECT_EQ(RunEvalTrajectory(args, out, err), 1);
  EXPECT_NE(err.str().find("/nonexistent/est.txt"), std::string::npos) << err.str();
  EXPECT_TRUE(out.str().empty());

  args.est = {late};
  std::ostringstream err2;
  EXPECT_EQ(RunEvalTrajectory(args, out, err2), 1);
  EXPECT_NE(err2.str().find("no estimate pose"), std::string::npos) << err2.str();
  std::filesystem::remove(gt);
  std::filesystem::remove(late);
}

// `exomap export poses` of a session without timestamps (every pose at t = 0) writes the
// keyframe index as t, so that `exomap eval trajectory` takes two exports of it.
TEST(EvalCommandTest, PosesExportedWithoutTimestampsAreEvaluated) {
  std::vector<TrajectoryPose> trajectory(20);
  for (size_t i = 0; i < trajectory.size(); ++i) {
    trajectory[i].vertex_id = static_cast<int64_t>(i);
    trajectory[i].T_map_base.translation = Eigen::Vector3d(0.1 * i, 0.02 * i * i, 0);
  }
  bool index_as_time = false;
  const std::vector<core::StampedPose> poses = PosesForTum(trajectory, &index_as_time);
  EXPECT_TRUE(index_as_time);
  ASSERT_EQ(poses.size(), 20u);
  EXPECT_EQ(poses[7].t, 7.0);
  const auto path = std::filesystem::temp_directory_path() /
                    ("untimed_" + std::to_string(getpid()) + ".txt");
  ASSERT_TRUE(core::WriteTumFile(path, poses).ok());
  EvalTrajectoryArgs args;
  args.est = {path.string()};
  args.gt = {path.string()};
  args.json = true;
  std::ostringstream out, err;
  EXPECT_EQ(RunEvalTrajectory(args, out, err), 0) << err.str();
  if (err.str().empty()) EXPECT_EQ(nlohmann::json::parse(out.str())["pairs"], 20);
  std::filesystem::remove(path);

  // Real timestamps are kept.
  for (size_t i = 0; i < trajectory.size(); ++i) trajectory[i].timestamp = 100 + 0.5 * i;
  EXPECT_EQ(PosesForTum(trajectory, &index_as_time)[3].t, 101.5);
  EXPECT_FALSE(index_as_time);
}

// ---- eval changes / eval map ----

std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   (name + "_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

// A 0.4 m square of points at height z, `step` apart, starting at (x0, 0).
std::vector<Eigen::Vector3f> Square(float x0, float step, float z = 0.5f) {
  std::vector<Eigen::Vector3f> points;
  for (float x = 0; x < 0.4f; x += step)
    for (float y = 0; y < 0.4f; y += step) points.push_back({x0 + x, y, z});
  return points;
}

TEST(EvalCommandTest, ChangesScoresDetectionsAndReverseSwapsLabels) {
  const auto dir = TempDir("eval_changes");
  // Ground truth: an object removed at x = 0 and added at x = 2.
  std::vector<Eigen::Vector3f> gt_points = Square(0, 0.01f);
  std::vector<int32_t> labels(gt_points.size(), 2);
  for (const auto& p : Square(2, 0.01f)) gt_points.push_back(p), labels.push_back(1);
  ASSERT_TRUE(core::WritePly(dir / "changes.ply", gt_points, labels).ok());
  ASSERT_TRUE(core::WritePly(dir / "added.ply", Square(2.025f, 0.05f)).ok());
  ASSERT_TRUE(core::WritePly(dir / "removed.ply", Square(0.025f, 0.05f)).ok());
  EvalChangesArgs args{.detected = dir.string(), .gt = (dir / "changes.ply").string(),
                       .json = true};
  std::ostringstream out, err;
  ASSERT_EQ(RunEvalChanges(args, out, err), 0) << err.str();
  const auto j = nlohmann::json::parse(out.str());
  EXPECT_DOUBLE_EQ(j["all"]["precision"].get<double>(), 1.0);
  EXPECT_GT(j["all"]["recall"].get<double>(), 0.9);
  EXPECT_LT(j["all"]["chamfer"].get<double>(), 0.03);

  args.reverse = true;  // now the added points sit where the ground truth says "removed"
  std::ostringstream reversed;
  ASSERT_EQ(RunEvalChanges(args, reversed, err), 0);
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(reversed.str())["all"]["precision"].get<double>(), 0);

  // With the maps around the merge, recall counts only what the maps hold: the current map
  // saw the whole added square (half of it reported), the prior map only half the removed one
  // (all of that reported).
  args.reverse = false;
  auto half = [](float x0) {
    std::vector<Eigen::Vector3f> points;
    for (const auto& p : Square(x0, 0.05f)) {
      if (p.x() < x0 + 0.2f) points.push_back(p);
    }
    return points;
  };
  ASSERT_TRUE(core::WritePly(dir / "added.ply", half(2.025f)).ok());
  ASSERT_TRUE(core::WritePly(dir / "after.ply", Square(2.025f, 0.05f)).ok());
  ASSERT_TRUE(core::WritePly(dir / "removed.ply", half(0.025f)).ok());
  ASSERT_TRUE(core::WritePly(dir / "before.ply", half(0.025f)).ok());
  std::ostringstream with_maps;
  ASSERT_EQ(RunEvalChanges(args, with_maps, err), 0) << err.str();
  const auto m = nlohmann::json::parse(with_maps.str());
  EXPECT_TRUE(m["recall_over_map_points"].get<bool>());
  EXPECT_DOUBLE_EQ(m["added"]["recall"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(m["removed"]["recall"].get<double>(), 1.0);
  EXPECT_LT(m["removed"]["coverage"].get<double>(), 0.7);
  std::filesystem::remove(dir / "before.ply");
  std::ostringstream one_map_err;
  EXPECT_EQ(RunEvalChanges(args, out, one_map_err), 1);
  EXPECT_NE(one_map_err.str().find("only one of"), std::string::npos) << one_map_err.str();

  args.detected = (dir / "missing").string();
  std::ostringstream missing_err;
  EXPECT_EQ(RunEvalChanges(args, out, missing_err), 1);
  EXPECT_NE(missing_err.str().find("added.ply"), std::string::npos) << missing_err.str();
  std::filesystem::remove_all(dir);
}

TEST(EvalCommandTest, MapReadsPlyAndOctrees) {
  const auto dir = TempDir("eval_map");
  ASSERT_TRUE(core::WritePly(dir / "world.ply", Square(0, 0.01f, 0.0f)).ok());
  ASSERT_TRUE(core::WritePly(dir / "map.ply", Square(0, 0.05f, 0.03f)).ok());
  octomap::OcTree tree(0.05);
  tree.updateNode(0.1, 0.1, 0.01, true);  // voxel centre at z = 0.025
  {
    std::ofstream ot(dir / "map.ot", std::ios::binary);
    ot << core::change::SerializeOctree(tree);
    std::ofstream bt(dir / "map.bt", std::ios::binary);
    bt << core::change::ExportBinaryOctree(tree);
  }
  for (const char* name : {"map.ply", "map.ot", "map.bt"}) {
    EvalMapArgs args{.map = (dir / name).string(), .gt = (dir / "world.ply").string(),
                     .json = true};
    std::ostringstream out, err;
    ASSERT_EQ(RunEvalMap(args, out, err), 0) << name << ": " << err.str();
    const auto j = nlohmann::json::parse(out.str());
    const double expected = std::string(name) == "map.ply" ? 0.03 : 0.025;
    EXPECT_NEAR(j["mean"].get<double>(), expected, 1e-3) << name;
    EXPECT_NEAR(j["p90"].get<double>(), expected, 1e-3) << name;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace exomap::client
