// Automatic retries end to end: real exomapd processes on one SQLite file, the real CLI. A
// walk refused by the merge's own checks (here: a daemon run with merge_limits that allow no
// move of an earlier walk) shows in `sessions show` as waiting for a retry; when a daemon
// with the usual limits later merges another walk of the same lab, the refused walk is
// merged by itself, with one automatic retry counted. What a user would notice if it broke:
// the refused walk stays out of the map until someone remerges it by hand.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "tests/core/merge/merge_test_world.h"
#include "tests/integration/daemon_process.h"

namespace exomap::testing {
namespace {

namespace mt = core::merge::testing;
using ::testing::HasSubstr;
using nlohmann::json;

class MergeRetriesIntegrationTest : public ::testing::Test {
 protected:
  void SetUp() override { store_ = dir_.path() / "exomap.db"; }

  // Simulates lab walk `i` of the test world into the store (no daemon may hold it).
  std::string StoreWalk(int i) {
    const sim::World world = sim::testing::TestWorld();
    auto renderer = sim::Renderer::Create(world);
    EXPECT_TRUE(renderer.ok()) << renderer.status().ToString();
    auto store = storage::SqliteStore::Open(store_);
    EXPECT_TRUE(store.ok()) << store.status().ToString();
    if (!renderer.ok() || !store.ok()) return "";
    auto walk = mt::SimulateAndStore(world, **renderer, mt::LabWalk(i), 61 + i,
                                     "lab walk " + std::to_string(i), store->get());
    EXPECT_TRUE(walk.ok()) << walk.status().ToString();
    return walk.ok() ? walk->session.header.id : "";
  }

  json Show(const std::string& id) {
    CommandResult r =
        RunBinary("exomap", {"--server", daemon_.address(), "sessions", "show", id, "--json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    json parsed = json::parse(r.out, nullptr, false);
    return parsed.contains("session") ? parsed["session"] : parsed;
  }

  // Waits (up to 5 minutes) until the session's merge has ended; returns its summary.
  json WaitUntilMergeEnded(const std::string& id) {
    for (int i = 0; i < 600; ++i) {
      json s = Show(id);
      const std::string state = s.value("state", "");
      if (state != "received" && state != "merging") return s;
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    ADD_FAILURE() << "the merge of " << id << " did not end";
    return {};
  }

  void StartDaemon(const std::vector<std::string>& args = {}) {
    ASSERT_TRUE(daemon_.Start(store_, args)) << daemon_.error();
  }
  void StopDaemon() { EXPECT_EQ(daemon_.Stop(SIGTERM), 0); }

  TempDir dir_;
  std::filesystem::path store_;
  DaemonProcess daemon_;
};

TEST_F(MergeRetriesIntegrationTest, ARefusedWalkMergesByItselfAfterALaterWalkOfTheSameLab) {
  const std::string first = StoreWalk(0), second = StoreWalk(1);
  StartDaemon();  // merges what is stored at start
  ASSERT_EQ(WaitUntilMergeEnded(first).value("state", ""), "merged");
  ASSERT_EQ(WaitUntilMergeEnded(second).value("state", ""), "merged");
  StopDaemon();

  const std::string refused = StoreWalk(2);
  const std::filesystem::path strict = dir_.path() / "strict.yaml";
  std::ofstream(strict) << "merge_limits:\n  max_translation_m: 0.000001\n"
                           "  max_rotation_rad: 0.000001\n  translation_per_metre: 0\n"
                           "  rotation_rad_per_metre: 0\n";
  StartDaemon({"--config", strict.string()});
  json waiting = WaitUntilMergeEnded(refused);
  ASSERT_EQ(waiting.value("state", ""), "rejected");
  EXPECT_THAT(waiting.value("reason", ""), HasSubstr("implausibl"));
  EXPECT_TRUE(waiting.value("retry_may_help", false));
  EXPECT_EQ(waiting.value("automatic_retries_left", -1), 3);
  EXPECT_THAT(waiting.value("what_to_do", ""), HasSubstr("by itself"));
  StopDaemon();

  const std::string later = StoreWalk(3);
  StartDaemon();
  ASSERT_EQ(WaitUntilMergeEnded(later).value("state", ""), "merged");
  json retried = WaitUntilMergeEnded(refused);
  EXPECT_EQ(retried.value("state", ""), "merged") << retried.dump();
  EXPECT_EQ(retried.value("automatic_retries", -1), 1);
  EXPECT_EQ(retried.value("what_to_do", "?"), "");
  StopDaemon();
}

}  // namespace
}  // namespace exomap::testing
