// The real `exomap` and `exomapd` binaries on command lines a person gets wrong: each usage
// error exits with 2 and prints ONE line on stderr that says what to type instead; --version,
// --help, an unreachable daemon and `bundle generate` behave as documented.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <regex>

#include "tests/integration/daemon_process.h"

namespace exomap::testing {
namespace {

using ::testing::HasSubstr;

// The number of lines of `text` ("a\n" is one line, "a\nb\n" two).
size_t Lines(const std::string& text) {
  return std::count(text.begin(), text.end(), '\n') + (!text.empty() && text.back() != '\n');
}

class CliUsageTest : public ::testing::Test {
 protected:
  void SetUp() override { unsetenv("EXOMAP_SERVER"); }

  // A YAML config file holding `text`, named so that the word "config" is not in its path.
  std::string Yaml(const std::string& name, const std::string& text) {
    const auto path = dir_.path() / (name + ".yaml");
    std::ofstream(path) << text;
    return path.string();
  }

  TempDir dir_;
};

struct UsageCase {
  std::string binary;
  std::vector<std::string> args;
  std::string hint;  // what the one line on stderr must say
};

TEST_F(CliUsageTest, UsageErrorsExitWithTwoAndOneLineSayingWhatToType) {
  const std::string out_dir = dir_.path().string();  // an existing directory
  const std::string typo = Yaml("typo", "lisen: 127.0.0.1:5\n");
  const std::string nested = Yaml("nested", "upload_limits:\n  max_foo: 1\n");
  const std::string bad_value = Yaml("bad_value", "max_message_bytes: lots\n");
  const std::vector<UsageCase> cases = {
      // exomapd: numbers that std::stol used to abort on, and the one-line parse errors.
      {"exomapd", {"--listen", "127.0.0.1:99999999999999999999"},
       "--listen must be HOST:PORT with a port 1-65535 (or 0 to pick a free one), e.g. "
       "127.0.0.1:50051; got '127.0.0.1:99999999999999999999'"},
      {"exomapd", {"--listen", "127.0.0.1:70000"}, "--listen must be HOST:PORT with a port"},
      {"exomapd", {"--listen", "127.0.0.1:http"}, "--listen must be HOST:PORT with a port"},
      {"exomapd", {"--bogus"}, "(see `exomapd --help`)"},
      // exomapd: config errors name "config FILE" once.
      {"exomapd", {"--config", typo}, "exomapd: config " + typo + ": unknown key 'lisen'\n"},
      {"exomapd", {"--config", nested},
       "exomapd: config " + nested + ": unknown key 'upload_limits.max_foo'\n"},
      {"exomapd", {"--config", bad_value},
       "exomapd: config " + bad_value + ": key 'max_message_bytes': cannot read value 'lots'\n"},
      // exomap --server: the port is checked, and the flag is taken after the subcommand.
      {"exomap", {"--server", "A:99999", "health"},
       "--server takes HOST:PORT with a port 1-65535, e.g. --server 127.0.0.1:50051; got "
       "'A:99999'"},
      {"exomap", {"health", "--server", "A:99999"}, "--server takes HOST:PORT"},
      {"exomap", {"sessions", "list", "--server", "127.0.0.1:0"}, "--server takes HOST:PORT"},
      {"exomap", {"--server", "127.0.0.1", "health"}, "--server takes HOST:PORT"},
      // Version numbers.
      {"exomap", {"rollback", "--to", "-1"},
       "--to: takes a map version number ≥ 0 (0: the empty map), got '-1'"},
      {"exomap", {"changes", "x", "--out", out_dir}, "takes a map version number ≥ 0 (0: the head)"},
      {"exomap", {"export", "cloud", "m.ply", "--version", "99999999999999999999"},
       "takes a map version number ≥ 0"},
      // Points and frame ranges, checked while the command line is parsed.
      {"exomap", {"plan", "--from", "bad", "--to", "1,2"},
       "--from: must be X,Y in metres, e.g. 1.5,-2; got 'bad' (see `exomap plan --help`)"},
      {"exomap", {"plan", "--from", "0,0", "--to", "1;2"}, "--to: must be X,Y in metres"},
      {"exomap",
       {"bundle", "import", "tum-rgbd", out_dir, "--trajectory", "t.txt", "--out", "o",
        "--frames", "bad"},
       "--frames: must be FIRST:LAST, e.g. 1:300; got 'bad' (see `exomap bundle import "
       "tum-rgbd --help`)"},
      {"exomap",
       {"bundle", "import", "euroc", out_dir, "--trajectory", "t.txt", "--out", "o", "--frames",
        "5:2"},
       "--frames: needs 1 <= FIRST <= LAST; got '5:2'"},
      // Export to a directory.
      {"exomap", {"export", "cloud", out_dir},
       out_dir + " is a directory; give the file to write, e.g. " + out_dir + "/map.ply"},
      // CLI11's own errors, on one line with the subcommand's --help.
      {"exomap", {}, "`exomap` needs a command: eval, plan, localize, upload, sessions, bundle, "
                     "export, versions, rollback, changes, vocabulary, health (see `exomap --help`)"},
      {"exomap", {"--server", "127.0.0.1:1", "bogus", "health"},
       "`exomap` takes no argument 'bogus' (see `exomap health --help`)"},
      {"exomap", {"bundle", "generate"}, "DIR is required (see `exomap bundle generate --help`)"},
      {"exomap", {"bundle", "generate", "x", "--keyframes", "99999999999999999999"},
       "--keyframes: takes a whole number 1-1000, got '99999999999999999999' (see `exomap "
       "bundle generate --help`)"},
      {"exomap", {"eval", "trajectory", "--est", "a", "--gt", "b", "--max-dt", "soon"},
       "--max-dt: takes a number > 0 (seconds), got 'soon' (see `exomap eval trajectory "
       "--help`)"},
      {"exomap", {"health", "--bogus"},
       "`exomap health` has no option --bogus (see `exomap health --help`)"},
      // Unknown commands name the word and the commands there are.
      {"exomap", {"frobnicate"},
       "'frobnicate' is no command of `exomap`; the commands are: eval, plan, localize, upload, "
       "sessions, bundle, export, versions, rollback, changes, vocabulary, health (see `exomap "
       "--help`)"},
      {"exomap", {"versions", "show", "1"},
       "'show' is no command of `exomap versions`; the commands are: list (see `exomap versions "
       "--help`)"},
      {"exomap", {"-x"}, "`exomap` has no option -x and needs a command: eval, plan,"},
      {"exomap", {"sessions"}, "`exomap sessions` needs a command: list, show, delete, watch"},
      {"exomap", {"export"}, "`exomap export` needs a command: poses,"},
      // Missing arguments.
      {"exomap", {"sessions", "show"}, "ID is required (see `exomap sessions show --help`)"},
      {"exomap", {"upload"}, "DIR is required (see `exomap upload --help`)"},
      {"exomap", {"upload", out_dir + "/missing"},
       "DIR: Directory does not exist: " + out_dir + "/missing"},
      {"exomap", {"export", "poses", "p.txt"}, "--session is required"},
      {"exomap", {"rollback"}, "--to is required (see `exomap rollback --help`)"},
      {"exomap", {"health", "--server"}, "--server needs a value after it (see `exomap health"},
      // Flags in the wrong place, or of another command.
      {"exomap", {"--json", "sessions", "list"},
       "--json belongs after the subcommand: `exomap sessions list ... --json` (see `exomap "
       "sessions list --help`)"},
      {"exomap", {"--wait", "upload", out_dir},
       "--wait belongs after the subcommand: `exomap upload ... --wait`"},
      {"exomap", {"health", "--json"}, "`exomap health` has no option --json"},
      {"exomap", {"health", "extra"}, "`exomap health` takes no argument 'extra'"},
      {"exomap", {"plan", "--from", "0,0", "--to", "1,2", "--clearance", "1"},
       "`exomap plan` has no option --clearance"},
      // Bad numbers.
      {"exomap", {"rollback", "--to", "1.5"}, "--to: takes a map version number ≥ 0"},
      {"exomap", {"localize", "--bundle", out_dir, "--vertex", "x"},
       "--vertex: takes a whole number, got 'x' (see `exomap localize --help`)"},
      {"exomap", {"bundle", "generate", "x", "--seed", "-1"},
       "--seed: takes a whole number ≥ 0, got '-1'"},
      {"exomap", {"bundle", "generate", "x", "--keyframes", "0"},
       "--keyframes: takes a whole number 1-1000, got '0'"},
      {"exomap", {"export", "elevation", out_dir, "--version", "-1"},
       "--version: takes a map version number ≥ 0 (0: the head), got '-1'"},
      {"exomap", {"export", "elevation", out_dir, "--threshold", "2"},
       "--threshold: takes a number from 0 to 1, got '2'"},
      {"exomap", {"eval", "trajectory", "--est", "a", "--gt", "b", "--segment", "0"},
       "--segment: takes a number > 0 (metres), got '0'"},
      // Connection flags that cannot work.
      {"exomap", {"--server", "127.0.0.1:65536", "health"}, "--server takes HOST:PORT"},
      {"exomap", {"health", "--tls-key", "k.pem"}, "--tls-cert and --tls-key must be given together"},
      // Export files in a folder that does not exist (checked before any call).
      {"exomap", {"export", "graph", out_dir + "/no/map.g2o"},
       "cannot write " + out_dir + "/no/map.g2o: there is no folder " + out_dir + "/no"},
      {"exomap", {"export", "poses", "--session", "x", out_dir + "/no/p.txt"},
       "there is no folder " + out_dir + "/no"},
      // exomapd: a config file that is not there, named once.
      {"exomapd", {"--config", out_dir + "/none.yaml"},
       "exomapd: config " + out_dir + "/none.yaml: no such file\n"},
      {"exomapd", {"--listen"}, "(see `exomapd --help`)"},
      // What was typed is echoed as one line a terminal shows as written, and bounded.
      {"exomap", {"bad\x1b[31mword"}, "'bad\\x1b[31mword' is no command of `exomap`"},
      {"exomap", {"two\nlines"}, "'two\\x0alines' is no command of `exomap`"},
      {"exomap", {"health", std::string(100000, 'w')},
       "`exomap health` takes no argument 'wwww"},
  };
  for (const UsageCase& c : cases) {
    std::string line = c.binary;
    for (const std::string& a : c.args) line += " " + a;
    if (line.size() > 200) line = line.substr(0, 200) + "...";
    CommandResult r = RunBinary(c.binary, c.args);
    EXPECT_EQ(r.exit_code, 2) << line << "\n" << r.err;
    EXPECT_EQ(Lines(r.err), 1u) << line << "\n" << r.err;
    EXPECT_LT(r.err.size(), 1200u) << line;  // a 100 KB word is cut in the middle
    EXPECT_THAT(r.err, HasSubstr(c.hint)) << line;
    EXPECT_EQ(r.err.rfind(c.binary + ": ", 0), 0u) << line << "\n" << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out_dir + ".partial")) << "export left a partial file";
}

TEST_F(CliUsageTest, VersionPrintsTheProjectVersion) {
  for (const std::string binary : {"exomap", "exomapd"}) {
    CommandResult r = RunBinary(binary, {"--version"});
    EXPECT_EQ(r.exit_code, 0) << binary << ": " << r.err;
    EXPECT_EQ(r.out, binary + " " EXOMAP_VERSION "\n");
  }
}

TEST_F(CliUsageTest, EverySubcommandsHelpListsTheConnectionFlags) {
  const std::vector<std::vector<std::string>> commands = {
      {"health"}, {"sessions"}, {"sessions", "list"}, {"rollback"}, {"export", "cloud"},
      {"plan"}, {"localize"}, {"bundle", "generate"}, {"eval", "trajectory"}};
  for (std::vector<std::string> args : commands) {
    args.push_back("--help");
    CommandResult r = RunBinary("exomap", args);
    EXPECT_EQ(r.exit_code, 0) << args[0] << ": " << r.err;
    for (const char* flag : {"--server", "--tls-ca", "--tls-cert", "--tls-key", "--token"}) {
      EXPECT_THAT(r.out, HasSubstr(flag)) << args[0] << " " << args[1];
    }
  }
}

TEST_F(CliUsageTest, AnUnreachableDaemonIsOneLineWithWhatToDo) {
  // Before and after the subcommand, and after a subcommand group.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--server", "127.0.0.1:1", "sessions", "list"},
        std::vector<std::string>{"health", "--server", "127.0.0.1:1"},
        std::vector<std::string>{"sessions", "--server", "127.0.0.1:1", "list"}}) {
    CommandResult r = RunBinary("exomap", args);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.err,
              "exomap: unavailable: cannot reach exomapd at 127.0.0.1:1 (is it running? start "
              "it with `exomapd --store FILE`, or pass --server HOST:PORT)\n");
  }
}

// The session id `bundle generate` printed ("wrote DIR: session ID, N keyframes").
std::string GeneratedId(const std::filesystem::path& dir, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"bundle", "generate", dir.string(), "--keyframes", "2"};
  args.insert(args.end(), extra.begin(), extra.end());
  CommandResult r = RunBinary("exomap", args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::smatch m;
  const std::regex session("session ([0-9a-f-]{36}),");
  return std::regex_search(r.out, m, session) ? m[1].str() : "";
}

TEST_F(CliUsageTest, GeneratedBundlesGetTheirOwnIdUnlessSeeded) {
  const std::string a = GeneratedId(dir_.path() / "a"), b = GeneratedId(dir_.path() / "b");
  ASSERT_FALSE(a.empty());
  EXPECT_NE(a, b) << "two runs without --seed wrote the same session id";
  EXPECT_TRUE(std::regex_match(a, std::regex("[0-9a-f]{8}-[0-9a-f]{4}-4[0-9a-f]{3}-[89ab][0-9a-f]{3}-[0-9a-f]{12}")))
      << a << " is not a UUID v4";
  const std::string s1 = GeneratedId(dir_.path() / "s1", {"--seed", "3"});
  const std::string s2 = GeneratedId(dir_.path() / "s2", {"--seed", "3"});
  ASSERT_FALSE(s1.empty());
  EXPECT_EQ(s1, s2) << "--seed is documented as deterministic";
}

}  // namespace
}  // namespace exomap::testing
