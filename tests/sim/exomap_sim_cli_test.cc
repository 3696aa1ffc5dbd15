// The real `exomap-sim` binary as a user runs it: it finds its scenarios without a path
// compiled in (next to the binary, or --scenarios), lists every scenario in --help, prints
// its version, and answers a wrong command line with exit 2 and ONE line saying what to type.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "tests/integration/daemon_process.h"

namespace exomap::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

// The number of lines of `text`.
size_t Lines(const std::string& text) {
  return std::count(text.begin(), text.end(), '\n') + (!text.empty() && text.back() != '\n');
}

// The scenarios of the source tree: every folder of sim/scenarios with a scenario file.
std::vector<std::string> SourceScenarios() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(fs::path(EXOMAP_SOURCE_DIR) / "sim/scenarios")) {
    if (fs::exists(entry.path() / "scenario.yaml") || fs::exists(entry.path() / "euroc.yaml")) {
      names.push_back(entry.path().filename().string());
    }
  }
  return names;
}

// exomap-sim copied into a folder of its own, without the scenarios beside it.
class CopiedSimTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(copy_.parent_path());
    fs::copy_file(BinaryPath("exomap-sim"), copy_);
    fs::create_directories(scenarios_ / "lobby");
    std::ofstream(scenarios_ / "lobby" / "scenario.yaml") << "world: world.yaml\n";
  }

  TempDir dir_;
  const fs::path copy_ = dir_.path() / "bin" / "exomap-sim";
  const fs::path scenarios_ = dir_.path() / "my-scenarios";
};

TEST(ExomapSimCliTest, HelpListsEveryScenarioOfTheSourceTree) {
  const std::vector<std::string> names = SourceScenarios();
  ASSERT_GE(names.size(), 4u);
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"--help"}, {"scenario", "--help"}}) {
    CommandResult r = RunBinary("exomap-sim", args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    for (const std::string& name : names) EXPECT_THAT(r.out, HasSubstr(name)) << args[0];
  }
}

TEST(ExomapSimCliTest, VersionPrintsTheProjectVersion) {
  CommandResult r = RunBinary("exomap-sim", {"--version"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "exomap-sim " EXOMAP_VERSION "\n");
}

TEST(ExomapSimCliTest, UsageErrorsExitWithTwoAndOneLineSayingWhatToType) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{}, "needs a command: scenario, walk, render-map (see `exomap-sim --help`)"},
      {{"scenaro"}, "'scenaro' is no command of `exomap-sim`"},
      {{"scenario", "human"}, "--out is required (see `exomap-sim scenario --help`)"},
      {{"scenario", "human", "--out", "x", "--bogus"}, "`exomap-sim scenario` has no option --bogus"},
      {{"scenario", "no-such", "--out", "x"}, "no scenario 'no-such'; the scenarios are: "},
      {{"walk", "--world", "w.yaml"}, "(see `exomap-sim walk --help`)"},
  };
  for (const auto& [args, hint] : cases) {
    CommandResult r = RunBinary("exomap-sim", args);
    const std::string line = args.empty() ? "(no arguments)" : args[0];
    EXPECT_EQ(r.exit_code, 2) << line << "\n" << r.err;
    EXPECT_EQ(Lines(r.err), 1u) << line << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(hint)) << line;
    EXPECT_EQ(r.err.rfind("exomap-sim: ", 0), 0u) << r.err;
  }
}

TEST_F(CopiedSimTest, WithoutScenariosBesideItTheErrorNamesTheFlag) {
  CommandResult r = RunBinary(copy_.string(), {"scenario", "human", "--out", "x"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(Lines(r.err), 1u) << r.err;
  EXPECT_THAT(r.err, HasSubstr("no scenarios folder in " + (copy_.parent_path() / "scenarios").string()));
  EXPECT_THAT(r.err, HasSubstr("--scenarios DIR"));
}

TEST_F(CopiedSimTest, FindsTheScenariosOfTheFlagOrOfAnInstalledPrefix) {
  CommandResult flag = RunBinary(copy_.string(), {"--scenarios", scenarios_.string(), "--help"});
  EXPECT_EQ(flag.exit_code, 0) << flag.err;
  EXPECT_THAT(flag.out, HasSubstr("Scenarios: lobby (in " + scenarios_.string() + ")"));
  EXPECT_THAT(flag.out, Not(HasSubstr("planning-demo")));

  const fs::path installed = dir_.path() / "share" / "exomap" / "scenarios";
  fs::create_directories(installed.parent_path());
  fs::rename(scenarios_, installed);
  CommandResult prefix = RunBinary(copy_.string(), {"scenario", "--help"});
  EXPECT_EQ(prefix.exit_code, 0) << prefix.err;
  EXPECT_THAT(prefix.out, HasSubstr("lobby (in " + installed.string() + ")"));
}

}  // namespace
}  // namespace exomap::testing
