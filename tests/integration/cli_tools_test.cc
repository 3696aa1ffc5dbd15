// The CLI in the tools robotics engineers already use, against a real exomapd: `upload
// --wait` through a pipe (CI logs) prints plain progress lines, and `sessions watch` follows
// a merge to its end.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>
#include <nlohmann/json.hpp>

#include "tests/integration/daemon_process.h"

namespace exomap::testing {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  for (char c : text) {
    if (c == '\n') {
      lines.push_back(line);
      line.clear();
    } else {
      line.push_back(c);
    }
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

class CliToolsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    unsetenv("EXOMAP_SERVER");
    ASSERT_TRUE(daemon_.Start(dir_.path() / "store" / "exomap.db")) << daemon_.error();
  }

  CommandResult Cli(std::vector<std::string> args) {
    args.insert(args.begin(), {"--server", daemon_.address()});
    return RunBinary("exomap", args);
  }

  // A synthetic walk of the default room: without a seed each bundle is the same walk under
  // a new session id, so the second one merges with inter-session edges to the first.
  std::string Bundle(const std::string& name, const std::vector<std::string>& seed = {}) {
    const std::string dir = (dir_.path() / name).string();
    std::vector<std::string> args = {"bundle", "generate", dir, "--keyframes", "5"};
    args.insert(args.end(), seed.begin(), seed.end());
    CommandResult gen = RunBinary("exomap", args);
    EXPECT_EQ(gen.exit_code, 0) << gen.err;
    return dir;
  }

  // Uploads without waiting; returns the session id.
  std::string Upload(const std::string& bundle) {
    CommandResult up = Cli({"upload", bundle, "--json"});
    EXPECT_EQ(up.exit_code, 0) << up.err;
    return up.exit_code == 0 ? json::parse(up.out)["session"]["id"].get<std::string>() : "";
  }

  TempDir dir_;
  DaemonProcess daemon_;
};

TEST_F(CliToolsTest, UploadWaitThroughAPipePrintsPlainProgressLines) {
  ASSERT_EQ(Cli({"upload", Bundle("first"), "--wait"}).exit_code, 0);
  CommandResult up = Cli({"upload", Bundle("second"), "--wait"});  // stderr is a pipe here
  ASSERT_EQ(up.exit_code, 0) << up.err;
  EXPECT_THAT(up.out, HasSubstr("merge: merged"));
  EXPECT_EQ(up.err.find('\r'), std::string::npos) << up.err;
  const std::vector<std::string> lines = SplitLines(up.err);
  ASSERT_GE(lines.size(), 2u) << "expected a line per merge stage, got:\n" << up.err;
  const std::regex progress(R"(merge: [a-z]+ \d{1,3} %)");
  for (const std::string& line : lines) {
    EXPECT_TRUE(std::regex_match(line, progress)) << "not a progress line: '" << line << "'";
  }
  // Which stages appear is the server's: a watch gets the latest event, so a stage over
  // within milliseconds may be skipped. Only the form is checked.

  // --json keeps stderr quiet as before, and stdout is the JSON alone.
  CommandResult quiet = Cli({"upload", Bundle("third"), "--wait", "--json"});
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(json::parse(quiet.out)["state"], "merged");
}

TEST_F(CliToolsTest, SessionsWatchFollowsAMergeToItsEndAndReportsADoneSessionAtOnce) {
  const std::string first = Upload(Bundle("first"));
  CommandResult watched = Cli({"sessions", "watch", first});
  EXPECT_EQ(watched.exit_code, 0) << watched.err;
  EXPECT_THAT(watched.out, HasSubstr("merge: merged, map version 1"));

  // Already merged: the same answer at once, also as JSON.
  CommandResult again = Cli({"sessions", "watch", first, "--json"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(json::parse(again.out)["state"], "merged");

  // Another building: disconnected, with the reason; still exit 0 (it is in the map).
  const std::string other = Upload(Bundle("other", {"--seed", "8"}));
  CommandResult disconnected = Cli({"sessions", "watch", other});
  EXPECT_EQ(disconnected.exit_code, 0) << disconnected.err;
  EXPECT_THAT(disconnected.out, HasSubstr("merge: disconnected (no keyframe registered"));

  CommandResult unknown = Cli({"sessions", "watch", "00000000-0000-4000-8000-000000000000"});
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_THAT(unknown.err, HasSubstr("not found"));
}

}  // namespace
}  // namespace exomap::testing
