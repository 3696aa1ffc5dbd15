// The layering of docs/architecture.md: core/ never includes gRPC, protobuf or SQLite;
// storage/ never includes gRPC or protobuf; the simulator sim/ is a tool on top of core/ (and
// the client's bundle writer) that never includes the server, the store or the tests.
// client/ never includes server/ (what both need is in api/), and api/ includes neither.
// Scans every source file's #include lines.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "tests/temp_dir.h"

namespace {

namespace fs = std::filesystem;

// Returns "file:line: include" for every include under `root` matching `forbidden`.
std::vector<std::string> ForbiddenIncludesUnder(const fs::path& root, const std::regex& forbidden) {
  std::vector<std::string> hits;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".h" && ext != ".cc" && ext != ".cpp" && ext != ".hpp") continue;
    std::ifstream in(entry.path());
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (line.find("#include") != std::string::npos && std::regex_search(line, forbidden)) {
        hits.push_back(entry.path().string() + ":" + std::to_string(n) + ": " + line);
      }
    }
  }
  return hits;
}

// The same for `folder` of the source tree.
std::vector<std::string> ForbiddenIncludes(const std::string& folder, const std::regex& forbidden) {
  return ForbiddenIncludesUnder(fs::path(EXOMAP_SOURCE_DIR) / folder, forbidden);
}

// What client/ may not include: the daemon's code ("server/...", quoted, so a system header
// such as <grpcpp/server.h> does not count).
const std::regex kServerInclude(R"("server/)");
// What api/ may not include: the daemon's or the client library's code.
const std::regex kServerOrClientInclude(R"("(server|client)/)");

// Writes `text` as a source file `relative` under `root`.
void WriteSource(const fs::path& root, const std::string& relative, const std::string& text) {
  fs::create_directories((root / relative).parent_path());
  std::ofstream(root / relative) << text;
}

TEST(DependencyRuleTest, CoreKnowsNothingOfGrpcProtobufOrSqlite) {
  const std::regex forbidden(R"(grpc|protobuf|\.pb\.h|sqlite|exomap/v1|storage/|server/|client/)");
  EXPECT_THAT(ForbiddenIncludes("core", forbidden), ::testing::IsEmpty());
}

TEST(DependencyRuleTest, StorageKnowsNothingOfGrpcOrProtobuf) {
  const std::regex forbidden(R"(grpc|protobuf|\.pb\.h|exomap/v1|server/|client/)");
  EXPECT_THAT(ForbiddenIncludes("storage", forbidden), ::testing::IsEmpty());
}

TEST(DependencyRuleTest, SimUsesNeitherServerNorStorageNorTests) {
  const std::regex forbidden(R"(grpc|protobuf|\.pb\.h|sqlite|exomap/v1|server/|storage/|"tests/)");
  EXPECT_THAT(ForbiddenIncludes("sim", forbidden), ::testing::IsEmpty());
}

TEST(DependencyRuleTest, ClientNeverIncludesServer) {
  EXPECT_THAT(ForbiddenIncludes("client", kServerInclude), ::testing::IsEmpty());
}

TEST(DependencyRuleTest, ApiIncludesNeitherServerNorClient) {
  EXPECT_THAT(ForbiddenIncludes("api", kServerOrClientInclude), ::testing::IsEmpty());
}

TEST(DependencyRuleTest, TheClientRuleDetectsAViolation) {
  exomap::testing::TempDir tree;
  WriteSource(tree.path(), "client/ok.cc",
              "#include \"api/session_convert.h\"\n#include <grpcpp/server.h>\n");
  EXPECT_THAT(ForbiddenIncludesUnder(tree.path(), kServerInclude), ::testing::IsEmpty());
  WriteSource(tree.path(), "client/bad.cc", "#include \"server/merge_queue.h\"\n");
  EXPECT_THAT(ForbiddenIncludesUnder(tree.path(), kServerInclude),
              ::testing::ElementsAre(::testing::HasSubstr("bad.cc:1:")));
  WriteSource(tree.path(), "client/bad.cc", "#include \"client/exomap_client.h\"\n");
  EXPECT_THAT(ForbiddenIncludesUnder(tree.path(), kServerOrClientInclude),
              ::testing::ElementsAre(::testing::HasSubstr("bad.cc:1:")));
}

TEST(DependencyRuleTest, TheRuleDetectsAViolation) {
  // The scan itself must work: the server does include gRPC.
  EXPECT_THAT(ForbiddenIncludes("server", std::regex("grpcpp")), ::testing::Not(::testing::IsEmpty()));
}

}  // namespace
