// The paper's Section IV-D experiment against a real exomapd, through the real CLI: the
// simulator's planning-demo walks are uploaded one by one, and after each the same query
// from the corridor to the office is planned. Expected (paper Fig. 5): direct through the
// corridor; rerouted through the meeting room once an obstacle blocks the corridor; direct
// again once it is gone.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/integration/daemon_process.h"

namespace exomap::testing {
namespace {

struct Plan {
  std::string status;
  double length = 0;
  int64_t version = 0;
  std::vector<std::string> places;
  bool Passes(const std::string& place) const {
    return std::find(places.begin(), places.end(), place) != places.end();
  }
};

std::string PointArg(const nlohmann::json& xyz) {
  std::ostringstream s;
  s << xyz[0].get<double>() << "," << xyz[1].get<double>();
  return s.str();
}

class PlanningDemoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    CommandResult sim = RunBinary("exomap-sim", {"scenario", "planning-demo", "--out",
                                                 (dir_.path() / "demo").string(), "--seed", "1"});
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    std::ifstream in(dir_.path() / "demo" / "scenario.json");
    scenario_ = nlohmann::json::parse(in);
    ASSERT_TRUE(daemon_.Start(dir_.path() / "exomap.db")) << daemon_.error();
  }

  void UploadAndWait(const std::string& session_dir) {
    CommandResult up = RunBinary("exomap", {"--server", daemon_.address(), "upload",
                                            (dir_.path() / "demo" / session_dir).string(), "--wait"});
    ASSERT_EQ(up.exit_code, 0) << up.out << up.err;
    ASSERT_NE(up.out.find("merge: merged"), std::string::npos) << up.out;
  }

  Plan PlanQuery() {
    const nlohmann::json& query = scenario_["query"];
    CommandResult run = RunBinary("exomap", {"--server", daemon_.address(), "plan", "--from",
                                             PointArg(query["start"]), "--to",
                                             PointArg(query["goal"]), "--json"});
    nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
    Plan plan;
    if (j.is_discarded()) {
      ADD_FAILURE() << "plan printed no JSON: " << run.out << run.err;
      return plan;
    }
    plan.status = j["status"];
    plan.length = j["length"];
    plan.version = j["version"];
    plan.places = j["places"].get<std::vector<std::string>>();
    return plan;
  }

  TempDir dir_;
  DaemonProcess daemon_;
  nlohmann::json scenario_;
};

std::string Describe(const Plan& p) {
  std::string places;
  for (const std::string& l : p.places) places += " " + l;
  return p.status + " length " + std::to_string(p.length) + " places" + places;
}

TEST_F(PlanningDemoTest, DirectThenReroutedThroughTheMeetingRoomThenDirectAgain) {
  UploadAndWait("s1");
  const Plan first = PlanQuery();
  ASSERT_EQ(first.status, "OK") << Describe(first);
  EXPECT_EQ(first.version, 1);
  EXPECT_FALSE(first.Passes("meeting_room")) << Describe(first);
  EXPECT_TRUE(first.Passes("corridor")) << Describe(first);

  UploadAndWait("s2");  // an obstacle now blocks the corridor half way
  const Plan second = PlanQuery();
  ASSERT_EQ(second.status, "OK") << Describe(second);
  EXPECT_EQ(second.version, 2);
  EXPECT_TRUE(second.Passes("meeting_room")) << Describe(second);
  EXPECT_GT(second.length, first.length + 1.0) << "the detour must be longer";

  UploadAndWait("s3");  // the obstacle is gone
  const Plan third = PlanQuery();
  ASSERT_EQ(third.status, "OK") << Describe(third);
  EXPECT_EQ(third.version, 3);
  EXPECT_FALSE(third.Passes("meeting_room")) << Describe(third);
  EXPECT_NEAR(third.length, first.length, 0.1 * first.length) << "the short route is back";

  // Rolling back to version 2 brings the obstacle, and the detour, back.
  CommandResult rollback = RunBinary("exomap", {"--server", daemon_.address(), "rollback", "--to", "2"});
  ASSERT_EQ(rollback.exit_code, 0) << rollback.out << rollback.err;
  const Plan rolled_back = PlanQuery();
  ASSERT_EQ(rolled_back.status, "OK") << Describe(rolled_back);
  EXPECT_EQ(rolled_back.version, 2);
  EXPECT_TRUE(rolled_back.Passes("meeting_room")) << Describe(rolled_back);
}

}  // namespace
}  // namespace exomap::testing
