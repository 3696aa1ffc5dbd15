// The CLI in the tools robotics engineers already use, against a real exomapd: `upload
// --wait` through a pipe (CI logs) prints plain progress lines, `sessions watch` follows a
// merge to its end, and `export graph` writes a g2o file that a parser of ours does not
// write (a few lines of Python) reads with the counts the CLI reports.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <functional>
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

// A g2o reader that is not ours: counts VERTEX_SE3:QUAT and EDGE_SE3:QUAT lines with the
// standard field counts, checks ids are unique and every edge's ends exist, and prints the
// counts as JSON (an exception, and a non-zero exit, on anything else).
constexpr const char* kPythonG2oReader = R"(import json, sys
vertices, edges, sessions = {}, [], []
for line in open(sys.argv[1]):
    f = line.split()
    if not f:
        continue
    if f[0] == '#':
        if len(f) > 1 and f[1] == 'session':
            sessions.append({'id': f[2], 'first_id': int(f[4]), 'vertices': int(f[6])})
        continue
    if f[0] == 'VERTEX_SE3:QUAT':
        assert len(f) == 9, line
        i = int(f[1])
        assert i not in vertices, 'duplicate vertex %d' % i
        vertices[i] = [float(x) for x in f[2:]]
    elif f[0] == 'EDGE_SE3:QUAT':
        assert len(f) == 31, line
        edges.append((int(f[1]), int(f[2]), [float(x) for x in f[3:]]))
    else:
        raise ValueError('unknown tag ' + f[0])
for a, b, _ in edges:
    assert a in vertices and b in vertices, (a, b)
def session_of(i):
    return next(s['id'] for s in sessions if s['first_id'] <= i < s['first_id'] + s['vertices'])
cross = sum(1 for a, b, _ in edges if session_of(a) != session_of(b))
print(json.dumps({'vertices': len(vertices), 'edges': len(edges), 'cross': cross,
                  'sessions': sessions}))
)";

// Runs the Python reader on `file`; its JSON output, or null when it failed.
json ReadG2oInPython(const std::filesystem::path& dir, const std::filesystem::path& file) {
  const auto script = dir / "read_g2o.py";
  std::ofstream(script) << kPythonG2oReader;
  const std::string command = "python3 " + script.string() + " " + file.string();
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return nullptr;
  std::string out;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof(buffer), pipe)) out.append(buffer, n);
  if (pclose(pipe) != 0) return nullptr;
  return json::parse(out);
}

// The number of pose lines `export poses` writes for a session (after its header line).
size_t ExportedPoses(const CommandResult& exported, const std::string& file) {
  EXPECT_EQ(exported.exit_code, 0) << exported.err;
  std::ifstream in(file);
  std::string line;
  size_t rows = 0;
  while (std::getline(in, line)) rows += !line.empty() && line[0] != '#';
  return rows;
}

TEST_F(CliToolsTest, ExportGraphWritesG2oThatAnotherReaderLoadsWithTheReportedCounts) {
  CommandResult empty = Cli({"export", "graph", (dir_.path() / "empty.g2o").string()});
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_THAT(empty.err, HasSubstr("the map is empty"));

  int64_t merged_edges = 0;  // inter-session edges the merges report
  for (const char* name : {"first", "second"}) {
    CommandResult up = Cli({"upload", Bundle(name), "--wait", "--json"});
    ASSERT_EQ(up.exit_code, 0) << up.err;
    merged_edges += json::parse(up.out)["inter_session_edges"].get<int64_t>();
  }
  ASSERT_GT(merged_edges, 0) << "the second walk of the same room should link to the first";

  const auto file = dir_.path() / "map.g2o";
  CommandResult exported = Cli({"export", "graph", file.string()});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".partial"));
  const json read = ReadG2oInPython(dir_.path(), file);
  ASSERT_FALSE(read.is_null()) << "python3 could not read " << file;

  CommandResult list = Cli({"sessions", "list", "--json"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  int64_t vertices = 0, session_edges = 0;
  const json listed = json::parse(list.out);
  for (const json& s : listed["sessions"]) {
    vertices += s["vertex_count"].get<int64_t>();
    session_edges += s["edge_count"].get<int64_t>();
  }
  EXPECT_EQ(read["vertices"], vertices);
  EXPECT_EQ(read["edges"], session_edges + merged_edges);
  EXPECT_EQ(read["cross"], merged_edges);
  ASSERT_EQ(read["sessions"].size(), 2u);
  int64_t poses = 0;
  for (const json& s : read["sessions"]) {
    const std::string tum = (dir_.path() / "poses.txt").string();
    poses += ExportedPoses(Cli({"export", "poses", "--session", s["id"], tum}), tum);
  }
  EXPECT_EQ(poses, vertices);
  EXPECT_THAT(exported.out, HasSubstr(std::to_string(vertices) + " vertices"));
}

// The ids of the stored sessions, in upload order.
std::vector<std::string> StoredIds(const CommandResult& list) {
  EXPECT_EQ(list.exit_code, 0) << list.err;
  std::vector<std::string> ids;
  if (list.exit_code != 0) return ids;
  const json listed = json::parse(list.out);
  for (const json& s : listed["sessions"]) ids.push_back(s["id"]);
  return ids;
}

// `exomap upload` refuses exactly the bundles `exomap bundle validate` refuses, with the same
// one line, and the daemon stores nothing of them: a keyframe folder of no vertex, symbolic
// links (out of the bundle, or in place of a keyframe's file), and a broken last keyframe
// (found while the upload streams).
TEST_F(CliToolsTest, UploadRefusesWhatBundleValidateRefusesAndStoresNothing) {
  namespace fs = std::filesystem;
  const std::string stored = Upload(Bundle("stored"));
  ASSERT_FALSE(stored.empty());
  struct Case {
    std::string name;
    std::function<void(const fs::path&)> edit;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"extra", [](const fs::path& d) { fs::create_directories(d / "keyframes/99"); },
       "exomap: invalid argument: keyframes/99: not the folder of a vertex in graph.g2o\n"},
      {"etc",
       [](const fs::path& d) {
         fs::create_directory_symlink("../../../../../etc", d / "keyframes/etc");
       },
       "exomap: invalid argument: keyframes/etc: is a symbolic link (to ../../../../../etc)"},
      {"linked_cloud",
       [](const fs::path& d) {
         fs::rename(d / "keyframes/1/cloud.ply", d.string() + ".ply");
         fs::create_symlink(d.string() + ".ply", d / "keyframes/1/cloud.ply");
       },
       "exomap: invalid argument: keyframes/1/cloud.ply: is a symbolic link"},
      {"truncated_last",
       [](const fs::path& d) { fs::resize_file(d / "keyframes/4/cloud.ply", 200); },
       "exomap: invalid argument: keyframes/4/cloud.ply: truncated"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path dir = Bundle(c.name);
    c.edit(dir);
    CommandResult validated = Cli({"bundle", "validate", dir.string()});
    CommandResult uploaded = Cli({"upload", dir.string()});
    EXPECT_EQ(validated.exit_code, 1);
    EXPECT_THAT(validated.err, HasSubstr(c.expected));
    EXPECT_EQ(uploaded.exit_code, validated.exit_code);
    EXPECT_EQ(uploaded.err, validated.err);
    EXPECT_EQ(uploaded.out, "");
  }
  EXPECT_EQ(StoredIds(Cli({"sessions", "list", "--json"})), std::vector<std::string>{stored});
}

}  // namespace
}  // namespace exomap::testing
