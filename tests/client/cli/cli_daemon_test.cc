// The real `exomap` against a real exomapd on a loopback port, for the defects of issue 16
// that need a daemon: poses of a session without timestamps go through our own `eval
// trajectory`, an export refused or failed leaves no file behind, and the daemon's log holds
// only its own log lines (no raw OctoMap output) after changes and exports.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "tests/integration/daemon_process.h"

namespace exomap::testing {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

class CliDaemonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    unsetenv("EXOMAP_SERVER");
    // DaemonProcess opens the daemon's log, STORE.exomapd.log, before exomapd creates the
    // store's folder: without the folder the log would be the test's own stderr.
    std::filesystem::create_directories(store_.parent_path());
    ASSERT_TRUE(daemon_.Start(store_)) << daemon_.error();
  }

  CommandResult Cli(std::vector<std::string> args) {
    args.insert(args.begin(), {"--server", daemon_.address()});
    return RunBinary("exomap", args);
  }

  // A synthetic walk (a new session id each call); `keep_times` false drops its
  // vertex_times.csv, which a bundle may lack (docs/formats.md: every timestamp is then 0).
  std::string Bundle(const std::string& name, bool keep_times = true) {
    const std::filesystem::path dir = dir_.path() / name;
    CommandResult gen =
        RunBinary("exomap", {"bundle", "generate", dir.string(), "--keyframes", "5"});
    EXPECT_EQ(gen.exit_code, 0) << gen.err;
    if (!keep_times) std::filesystem::remove(dir / "vertex_times.csv");
    return dir.string();
  }

  // Uploads and waits for the merge; returns the session id.
  std::string UploadMerged(const std::string& bundle) {
    CommandResult up = Cli({"upload", bundle, "--wait", "--json"});
    EXPECT_EQ(up.exit_code, 0) << up.err;
    if (up.exit_code != 0) return "";
    const json outcome = json::parse(up.out);
    EXPECT_EQ(outcome["state"], "merged") << up.out;
    return outcome["session_id"];
  }

  // The files `dir` holds, by name.
  static std::vector<std::string> FilesIn(const std::filesystem::path& dir) {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  TempDir dir_;
  std::filesystem::path store_ = dir_.path() / "store" / "exomap.db";
  DaemonProcess daemon_;
};

TEST_F(CliDaemonTest, PosesOfASessionWithoutTimestampsAreAcceptedByEvalTrajectory) {
  const std::string id = UploadMerged(Bundle("untimed", /*keep_times=*/false));
  ASSERT_FALSE(id.empty());
  const std::string first = (dir_.path() / "first.txt").string();
  const std::string second = (dir_.path() / "second.txt").string();
  CommandResult exported = Cli({"export", "poses", "--session", id, first});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_THAT(exported.out, HasSubstr("no timestamps in the session, t is the keyframe index"));
  ASSERT_EQ(Cli({"export", "poses", "--session", id, second}).exit_code, 0);

  // Two exports of one session match pose for pose (t = 0 for all once made eval refuse them).
  CommandResult eval =
      RunBinary("exomap", {"eval", "trajectory", "--est", first, "--gt", second, "--json"});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const json report = json::parse(eval.out);
  EXPECT_EQ(report["pairs"], 5) << eval.out;
  EXPECT_NEAR(report["ate_rmse"].get<double>(), 0.0, 1e-9) << eval.out;
}

TEST_F(CliDaemonTest, RefusedAndFailedExportsLeaveNoFileBehind) {
  UploadMerged(Bundle("walk"));
  const std::filesystem::path out = dir_.path() / "out";
  std::filesystem::create_directories(out);

  // A directory where the file should go: refused before anything is written.
  CommandResult into_dir = Cli({"export", "cloud", out.string()});
  EXPECT_EQ(into_dir.exit_code, 2) << into_dir.err;
  EXPECT_THAT(into_dir.err, HasSubstr("is a directory; give the file to write, e.g. "));

  // A folder that does not exist: refused before the call, naming the folder.
  const std::string missing = (out / "no" / "map.ply").string();
  CommandResult no_folder = Cli({"export", "cloud", missing});
  EXPECT_EQ(no_folder.exit_code, 2) << no_folder.err;
  EXPECT_EQ(no_folder.err, "exomap: cannot write " + missing + ": there is no folder " +
                               (out / "no").string() +
                               " (create it, or give a file in an existing folder)\n");

  // A version that does not exist: refused by the daemon, no partial file.
  CommandResult no_version = Cli({"export", "cloud", (out / "v9.ply").string(), "--version", "9"});
  EXPECT_EQ(no_version.exit_code, 1) << no_version.err;
  EXPECT_THAT(no_version.err, HasSubstr("no map version 9"));

  ASSERT_EQ(Cli({"export", "cloud", (out / "map.ply").string()}).exit_code, 0);
  EXPECT_EQ(FilesIn(out), std::vector<std::string>{"map.ply"});
  EXPECT_EQ(FilesIn(dir_.path()), (std::vector<std::string>{"out", "store", "walk"}));
}

TEST_F(CliDaemonTest, TheDaemonLogHoldsOnlyLogLinesAfterChangesAndExports) {
  UploadMerged(Bundle("first"));
  UploadMerged(Bundle("second"));
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"changes", "2", "--out", (dir_.path() / "changes").string(), "--with-maps"},
           {"export", "octomap", (dir_.path() / "map.bt").string()},
           {"export", "cloud", (dir_.path() / "map.ply").string()}}) {
    CommandResult r = Cli(args);
    EXPECT_EQ(r.exit_code, 0) << args[0] << ": " << r.err;
    EXPECT_EQ(r.err, "") << args[0];
  }
  // Reading the .bt back prints nothing either.
  CommandResult eval =
      RunBinary("exomap", {"eval", "map", "--map", (dir_.path() / "map.bt").string(), "--gt",
                           (dir_.path() / "map.ply").string()});
  EXPECT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_EQ(eval.err, "");

  ASSERT_EQ(daemon_.Stop(SIGTERM), 0);
  std::ifstream log(store_.string() + ".exomapd.log");
  ASSERT_TRUE(log) << "no daemon log next to the store";
  const std::regex log_line(R"(^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3} [a-z]+ .*)");
  std::string line;
  size_t lines = 0;
  while (std::getline(log, line)) {
    ++lines;
    EXPECT_TRUE(std::regex_match(line, log_line)) << "not a log line: '" << line << "'";
  }
  EXPECT_GT(lines, 3u);
}

}  // namespace
}  // namespace exomap::testing
