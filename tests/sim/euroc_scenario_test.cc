#include "sim/euroc_scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <nlohmann/json.hpp>

#include "core/io/ply.h"
#include "tests/missing_data.h"
#include "sim/changes.h"
#include "sim/world.h"
#include "tests/temp_dir.h"

namespace exomap::sim {
namespace {

namespace fs = std::filesystem;
const fs::path kData = exomap::testing::RealData();
const fs::path kScenario = fs::path(EXOMAP_SOURCE_DIR) / "sim/scenarios/euroc";
using exomap::testing::ScratchDir;  // tests/temp_dir.h: removed when the test exits

// Skips the calling test, saying why, when the real-data folder (EXOMAP_DATA_DIR, see
// docs/benchmarks.md) lacks the EuRoC files.
#define SKIP_WITHOUT_EUROC_DATA()                                                       \
  do {                                                                                  \
    auto spec_ = LoadEurocSpec(kScenario);                                              \
    ASSERT_TRUE(spec_.ok()) << spec_.status().ToString();                               \
    const core::Status data_ = CheckEurocData(*spec_, kData);                           \
    if (!data_.ok()) GTEST_SKIP() << data_.message();                                   \
  } while (0)

TEST(EurocScenarioTest, SpecDescribesSixFlightsOverTwoDaysInAValidRoom) {
  auto spec = LoadEurocSpec(kScenario);
  ASSERT_TRUE(spec.ok()) << spec.status().ToString();
  ASSERT_EQ(spec->sessions.size(), 6u);
  std::vector<int> days;
  for (const auto& s : spec->sessions) days.push_back(s.day);
  EXPECT_EQ(days, (std::vector<int>{1, 1, 1, 2, 2, 2}));
  auto world = LoadWorldYaml(spec->world);
  ASSERT_TRUE(world.ok()) << world.status().ToString();
  // The room contains every real trajectory's extent (x -3.8..2.3, y -2.5..3.5).
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(-3.8, -2.5), Eigen::Vector2d(2.3, 3.5)}) {
    const Room* room = RoomAt(*world, p);
    ASSERT_NE(room, nullptr);
    EXPECT_EQ(room->label, "vicon_room");
  }
  ASSERT_FALSE(spec->sessions[3].changes.empty());
  auto changes = LoadChangesYaml(spec->sessions[3].changes);
  ASSERT_TRUE(changes.ok()) << changes.status().ToString();
  EXPECT_TRUE(ApplyChanges(*world, *changes).ok());
}

TEST(EurocScenarioTest, MissingDataIsSaidPlainly) {
  auto spec = LoadEurocSpec(kScenario);
  ASSERT_TRUE(spec.ok());
  const core::Status s = CheckEurocData(*spec, "/nonexistent/data");
  EXPECT_EQ(s.code(), core::StatusCode::kNotFound);
  EXPECT_NE(s.message().find("--data"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("/nonexistent/data/euroc_groundtruth/V1_01_easy.txt"),
            std::string::npos)
      << s.message();
  EurocRunOptions o;
  o.scenario_dir = kScenario;
  o.data_dir = "/nonexistent/data";
  EXPECT_EQ(RunEurocScenario(o, ScratchDir("nodata")).status().code(), core::StatusCode::kNotFound);
}

TEST(EurocScenarioTest, KeyframeFittingKeepsTheCapWithoutTruncatingTheFlight) {
  Trajectory line;
  for (int i = 0; i <= 1000; ++i) {  // 100 m straight at 10 cm per pose
    StampedPose p;
    p.t = i * 0.1;
    p.pose.translation = Eigen::Vector3d(0.1 * i, 0, 1);
    line.push_back(p);
  }
  SessionSimOptions so;
  so.angle_from_heading = false;
  so.keyframe_max_interval = 1e9;
  const SessionSimOptions fitted = FitKeyframes(line, so, 50);
  const std::vector<size_t> idx = SelectKeyframes(line, fitted);
  EXPECT_LE(idx.size(), 50u);
  EXPECT_GE(idx.size(), 40u);
  EXPECT_GT(line[idx.back()].pose.translation.x(), 95.0);  // reaches the end of the flight
}

TEST(EurocScenarioTest, OneFlightUsesRealGroundTruthAndRealOdometry) {
  SKIP_WITHOUT_EUROC_DATA();
  EurocRunOptions o;
  o.scenario_dir = kScenario;
  o.data_dir = kData;
  o.width = 160;
  o.height = 120;
  o.max_keyframes = 25;
  o.only = {"V1_01"};
  o.ground_truth.spacing = 0.05;
  const fs::path out = ScratchDir("one");
  auto run = RunEurocScenario(o, out);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  ASSERT_EQ(run->sessions.size(), 1u);
  const SessionSimResult& r = run->sessions[0];
  const auto& vs = r.session.header.vertices;
  ASSERT_GE(vs.size(), 15u);
  EXPECT_LE(vs.size(), 25u);
  auto gt = core::ReadTum(kData / "euroc_groundtruth/V1_01_easy.txt");
  auto est = core::ReadTum(kData / "euroc_estimates/vislam_V1_01_run0.txt");
  auto written = core::ReadTum(out / "V1_01/ground_truth/poses.txt");
  ASSERT_TRUE(gt.ok() && est.ok() && written.ok());
  ASSERT_EQ(written->size(), vs.size());
  EXPECT_GT(PathLength(*written), 30.0);  // most of the 58.6 m flight, not a truncated start
  for (size_t k = 0; k < vs.size(); ++k) {
    auto truth = InterpolatePose(*gt, vs[k].timestamp);
    ASSERT_TRUE(truth.ok());
    EXPECT_LT(((*written)[k].pose.translation - truth->translation).norm(), 1e-6);
    EXPECT_EQ(vs[k].label, "vicon_room");
  }
  int odometry = 0;
  for (const core::Edge& e : r.session.header.edges) {
    if (e.kind != core::EdgeKind::kOdometry) continue;
    ++odometry;
    auto a = InterpolatePose(*est, vs[e.from].timestamp);
    auto b = InterpolatePose(*est, vs[e.to].timestamp);
    ASSERT_TRUE(a.ok() && b.ok());
    const Eigen::Isometry3d rel = a->ToIsometry().inverse() * b->ToIsometry();
    EXPECT_LT((e.T_from_to.translation - rel.translation()).norm(), 1e-6);
  }
  EXPECT_EQ(odometry, static_cast<int>(vs.size()) - 1);
  // The session's poses drift from the truth as the real estimate does: not zero, not wild.
  const Eigen::Isometry3d truth_m = r.world_T_map.inverse() * written->back().pose.ToIsometry();
  const double drift = (vs.back().T_m_b.translation - truth_m.translation()).norm();
  EXPECT_GT(drift, 0.005);
  EXPECT_LT(drift, 3.0);
  EXPECT_TRUE(fs::exists(out / "V1_01/graph.g2o"));
  EXPECT_TRUE(fs::exists(out / "scenario.json"));
  fs::remove_all(out);
}

TEST(EurocScenarioTest, SixSessionsTwoDaysAndDayTwoChanges) {
  SKIP_WITHOUT_EUROC_DATA();
  EurocRunOptions o;
  o.scenario_dir = kScenario;
  o.data_dir = kData;
  o.width = 80;
  o.height = 60;
  o.max_keyframes = 6;
  o.ground_truth.spacing = 0.05;
  const fs::path out = ScratchDir("six");
  auto run = RunEurocScenario(o, out);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  std::ifstream f(out / "scenario.json");
  const nlohmann::json doc = nlohmann::json::parse(f);
  ASSERT_EQ(doc["sessions"].size(), 6u);
  EXPECT_EQ(doc["sessions"][0]["dir"], "V1_01");
  EXPECT_EQ(doc["sessions"][0]["day"], 1);
  EXPECT_EQ(doc["sessions"][3]["dir"], "V2_01");
  EXPECT_EQ(doc["sessions"][3]["day"], 2);
  std::set<std::string> ids;
  for (const auto& s : doc["sessions"]) ids.insert(s["id"].get<std::string>());
  EXPECT_EQ(ids.size(), 6u);
  auto same_day = core::ReadPly(out / "V1_02/ground_truth/changes.ply");
  auto new_day = core::ReadPly(out / "V2_01/ground_truth/changes.ply");
  ASSERT_TRUE(same_day.ok()) << same_day.status().ToString();
  ASSERT_TRUE(new_day.ok()) << new_day.status().ToString();
  EXPECT_TRUE(same_day->points.empty());
  EXPECT_GT(new_day->points.size(), 100u);  // objects moved, added and removed overnight
  fs::remove_all(out);
}

// Every file of the tree under `dir`, relative path -> bytes.
std::map<std::string, std::string> ReadTree(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    files[fs::relative(e.path(), dir).string()] =
        std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return files;
}

TEST(EurocScenarioTest, SameSeedGivesByteIdenticalBundles) {
  SKIP_WITHOUT_EUROC_DATA();
  EurocRunOptions o;
  o.scenario_dir = kScenario;
  o.data_dir = kData;
  o.width = 80;
  o.height = 60;
  o.max_keyframes = 8;
  o.only = {"V2_01"};  // after the day-2 changes
  o.ground_truth.spacing = 0.1;
  const fs::path a = ScratchDir("det_a"), b = ScratchDir("det_b");
  ASSERT_TRUE(RunEurocScenario(o, a).ok());
  ASSERT_TRUE(RunEurocScenario(o, b).ok());
  const auto ta = ReadTree(a), tb = ReadTree(b);
  EXPECT_GT(ta.size(), 8u * 3);
  EXPECT_TRUE(ta == tb) << "two runs with the same seed differ";
  fs::remove_all(a);
  fs::remove_all(b);
}

}  // namespace
}  // namespace exomap::sim
