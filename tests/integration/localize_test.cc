// "Where am I?" against a real exomapd: the planning demo's first walk (seed 1) is merged,
// then keyframes of the same walk simulated with another seed (never uploaded: other
// noise, other drift, other exposure) are localized through the real client library, the
// CLI and a TrackSession stream. Truth comes from the simulator (tests/integration/map_truth.h).

#include <gtest/gtest.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "client/bundle/bundle.h"
#include "client/exomap_client.h"
#include "client/localization_client.h"
#include "client/navigation_client.h"
#include "tests/integration/daemon_process.h"
#include "tests/integration/map_truth.h"

namespace exomap::testing {
namespace {

using client::LocalizeKeyframe;

class LocalizeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    daemon_ = new DaemonProcess();
    for (const char* seed : {"1", "2"}) {
      CommandResult sim = RunBinary("exomap-sim", {"scenario", "planning-demo", "--out",
                                                   Scenario(seed).string(), "--seed", seed});
      ASSERT_EQ(sim.exit_code, 0) << sim.err;
    }
    ASSERT_TRUE(daemon_->Start(dir_->path() / "exomap.db")) << daemon_->error();
    CommandResult up = RunBinary("exomap", {"--server", daemon_->address(), "upload",
                                            (Scenario("1") / "s1").string(), "--wait"});
    ASSERT_EQ(up.exit_code, 0) << up.out << up.err;
    auto map_walks = ReadSimulatedWalks(Scenario("1"));
    ASSERT_TRUE(map_walks.ok()) << map_walks.status().ToString();
    map_walks->resize(1);  // only s1 is in the map
    client::ExomapClient client(daemon_->address());
    auto truth = MapTruth::Fetch(client, *map_walks);
    ASSERT_TRUE(truth.ok()) << truth.status().ToString();
    truth_ = new MapTruth(std::move(*truth));
    auto held_out = ReadSimulatedWalks(Scenario("2"));
    ASSERT_TRUE(held_out.ok()) << held_out.status().ToString();
    held_out_ = new SimulatedWalk((*held_out)[0]);  // s1 again, seed 2
  }

  static void TearDownTestSuite() {
    delete held_out_;
    delete truth_;
    delete daemon_;
    delete dir_;
  }

  void SetUp() override {
    ASSERT_NE(truth_, nullptr) << "the suite's set-up failed";
    client_ = std::make_unique<client::ExomapClient>(daemon_->address());
    localizer_ = std::make_unique<client::LocalizationClient>(client_->channel());
  }

  static std::filesystem::path Scenario(const std::string& seed) {
    return dir_->path() / ("demo-seed-" + seed);
  }

  static LocalizeKeyframe Keyframe(size_t index) {
    auto k = client::QueryFromBundle(held_out_->dir, held_out_->header,
                                     held_out_->header.vertices.at(index).id);
    EXPECT_TRUE(k.ok()) << k.status().ToString();
    return k.ok() ? *k : LocalizeKeyframe{};
  }

  static PoseError ErrorAt(const Eigen::Isometry3d& T_map_base, size_t index) {
    return ErrorOf(T_map_base, truth_->LocalTruth(held_out_->truth.at(index)));
  }

  int64_t HeadVersion() {
    int64_t head = -1;
    EXPECT_TRUE(client_->ListVersions(&head).ok());
    return head;
  }

  static TempDir* dir_;
  static DaemonProcess* daemon_;
  static MapTruth* truth_;
  static SimulatedWalk* held_out_;
  std::unique_ptr<client::ExomapClient> client_;
  std::unique_ptr<client::LocalizationClient> localizer_;
};

TempDir* LocalizeTest::dir_ = nullptr;
DaemonProcess* LocalizeTest::daemon_ = nullptr;
MapTruth* LocalizeTest::truth_ = nullptr;
SimulatedWalk* LocalizeTest::held_out_ = nullptr;

TEST_F(LocalizeTest, HeldOutKeyframesAreFoundNearTheirTruth) {
  const size_t n = held_out_->header.vertices.size();
  int queried = 0, within = 0, wrong = 0, settled_early = 0;
  for (size_t i = 0; i < n; i += 2) {
    LocalizeKeyframe k = Keyframe(i);
    k.T_odom_base.reset();
    auto answer = localizer_->Localize({k}, held_out_->header.camera);
    ASSERT_TRUE(answer.ok()) << answer.status().ToString();
    ++queried;
    if (!answer->localized()) continue;
    // The first round of two registrations agreed and the other candidates showed the
    // same place, so they were not registered (LocalizeOptions::registrations_per_round).
    settled_early += answer->result.candidates <= 2;
    const PoseError e = ErrorAt(answer->result.T_map_base, i);
    within += e.Within(0.10, 2.0);
    wrong += e.translation > 0.5;
    EXPECT_EQ(answer->result.covariance.rows(), 6);
    EXPECT_GT(answer->result.covariance(0, 0), 0);
  }
  EXPECT_GE(within, 0.9 * queried) << within << " of " << queried << " within 10 cm / 2 deg";
  EXPECT_EQ(wrong, 0) << "answers more than 0.5 m off";
  EXPECT_GE(settled_early, 0.5 * within) << "answers that needed only the first two candidates";
}

TEST_F(LocalizeTest, FiveKeyframesWithOdometryAreFoundNearTheirTruth) {
  const size_t n = held_out_->header.vertices.size();
  int queried = 0, within = 0, wrong = 0;
  for (size_t last = 4; last < n; last += 3) {
    std::vector<LocalizeKeyframe> keyframes;
    for (size_t i = last - 4; i <= last; ++i) keyframes.push_back(Keyframe(i));
    auto answer = localizer_->Localize(keyframes, held_out_->header.camera);
    ASSERT_TRUE(answer.ok()) << answer.status().ToString();
    ++queried;
    if (!answer->localized()) continue;
    const PoseError e = ErrorAt(answer->result.T_map_base, last);
    within += e.Within(0.10, 2.0);
    wrong += e.translation > 0.5;
  }
  EXPECT_GE(within, 0.95 * queried) << within << " of " << queried << " within 10 cm / 2 deg";
  EXPECT_EQ(wrong, 0);
}

TEST_F(LocalizeTest, APlaceTheMapHasNeverSeenIsNotLocalized) {
  const std::filesystem::path elsewhere = dir_->path() / "elsewhere";
  CommandResult gen = RunBinary("exomap", {"bundle", "generate", elsewhere.string(),
                                           "--keyframes", "6", "--seed", "7"});
  ASSERT_EQ(gen.exit_code, 0) << gen.err;
  auto header = client::ReadBundleHeader(elsewhere);
  ASSERT_TRUE(header.ok()) << header.status().ToString();
  for (const core::Vertex& v : header->vertices) {
    auto k = client::QueryFromBundle(elsewhere, *header, v.id);
    ASSERT_TRUE(k.ok()) << k.status().ToString();
    k->T_odom_base.reset();
    auto answer = localizer_->Localize({*k}, header->camera);
    ASSERT_TRUE(answer.ok()) << answer.status().ToString();
    EXPECT_FALSE(answer->localized()) << "vertex " << v.id;
    EXPECT_FALSE(answer->result.reason.empty());
  }
}

TEST_F(LocalizeTest, BadRequestsAreRefusedAndTheMapStaysAsItWas) {
  const int64_t before = HeadVersion();
  const core::CameraCalibration camera = held_out_->header.camera;
  auto empty = localizer_->Localize({}, camera);
  EXPECT_EQ(empty.status().code(), core::StatusCode::kInvalidArgument);

  core::CameraCalibration wrong_size = camera;
  wrong_size.width = camera.width / 2;
  auto mismatch = localizer_->Localize({Keyframe(0)}, wrong_size);
  EXPECT_EQ(mismatch.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(mismatch.status().message().find("does not match"), std::string::npos)
      << mismatch.status().message();

  std::vector<LocalizeKeyframe> with_nan = {Keyframe(0), Keyframe(1)};
  with_nan[1].T_odom_base->translation.x() = std::nan("");
  auto nan = localizer_->Localize(with_nan, camera);
  EXPECT_EQ(nan.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(nan.status().message().find("keyframe 1"), std::string::npos);

  LocalizeKeyframe tiny;
  tiny.color_png = "x";
  tiny.T_odom_base = core::Pose();
  auto many = localizer_->Localize(std::vector<LocalizeKeyframe>(10000, tiny), camera);
  EXPECT_EQ(many.status().code(), core::StatusCode::kResourceExhausted) << many.status().ToString();

  LocalizeKeyframe garbage = Keyframe(0);
  garbage.color_png = "\x89PNG\r\n\x1a\n not really";
  auto undecodable = localizer_->Localize({garbage}, camera);
  EXPECT_EQ(undecodable.status().code(), core::StatusCode::kInvalidArgument);

  EXPECT_EQ(HeadVersion(), before);
  LocalizeKeyframe good = Keyframe(2);
  good.T_odom_base.reset();
  auto still = localizer_->Localize({good}, camera);
  ASSERT_TRUE(still.ok()) << still.status().ToString();
  EXPECT_TRUE(still->localized()) << still->result.reason;
}

TEST_F(LocalizeTest, TrackingAWalkPlacesItsOdometryAndPlansFromHere) {
  client::NavigationClient navigation(client_->channel());
  client::Navigator navigator(*localizer_, navigation, held_out_->header.camera);
  EXPECT_EQ(navigator.PlanFromHere(client::PlanGoal::Label("office")).status().code(),
            core::StatusCode::kFailedPrecondition);
  const size_t n = held_out_->header.vertices.size();
  int scored = 0, within = 0;
  for (size_t i = 0; i < n; ++i) {
    const LocalizeKeyframe k = Keyframe(i);
    auto answer = navigator.AddKeyframe(k);
    ASSERT_TRUE(answer.ok()) << answer.status().ToString();
    if (i < 5) continue;
    const std::optional<Eigen::Isometry3d> here = navigator.MapPoseOf(*k.T_odom_base);
    ++scored;
    if (here && ErrorAt(*here, i).Within(0.10, 2.0)) ++within;
  }
  EXPECT_GE(within, 0.9 * scored) << within << " of " << scored << " keyframes from the 6th on";
  auto plan = navigator.PlanFromHere(client::PlanGoal::Label("office"));
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  EXPECT_TRUE(plan->ok()) << plan->message;
  EXPECT_TRUE(navigator.Finish().ok());
}

TEST_F(LocalizeTest, TheCliPrintsTheAnswerAsJson) {
  const int64_t vertex = held_out_->header.vertices.at(4).id;
  CommandResult run = RunBinary("exomap", {"--server", daemon_->address(), "localize",
                                           "--bundle", held_out_->dir.string(), "--vertex",
                                           std::to_string(vertex), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << run.out;
  EXPECT_EQ(j["status"], "LOCALIZED");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["covariance"].size(), 36u);
  auto map_walks = ReadSimulatedWalks(Scenario("1"));
  ASSERT_TRUE(map_walks.ok());
  EXPECT_EQ(j["session_id"], (*map_walks)[0].header.id) << "the map's only session";
  EXPECT_GT(j["inliers"].get<int>(), 0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(j["pose"]["x"].get<double>(), j["pose"]["y"].get<double>(),
                                       j["pose"]["z"].get<double>());
  pose.linear() = Eigen::Quaterniond(j["pose"]["qw"].get<double>(), j["pose"]["qx"].get<double>(),
                                     j["pose"]["qy"].get<double>(), j["pose"]["qz"].get<double>())
                      .normalized()
                      .toRotationMatrix();
  EXPECT_TRUE(ErrorAt(pose, 4).Within(0.10, 2.0));

  CommandResult usage = RunBinary("exomap", {"--server", daemon_->address(), "localize"});
  EXPECT_EQ(usage.exit_code, 2) << usage.out << usage.err;
}

}  // namespace
}  // namespace exomap::testing
