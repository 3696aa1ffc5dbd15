// The layering of docs/architecture.md: core/ never includes gRPC, protobuf or SQLite;
// storage/ never includes gRPC or protobuf; the simulator sim/ is a tool on top of core/ (and
// the client's bundle writer) that never includes the server, the store or the tests.
// Scans every source file's #include lines.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

namespace {

namespace fs = std::filesystem;

// Returns "file:line: include" for every include in `folder` matching `forbidden`.
std::vector<std::string> ForbiddenIncludes(const std::string& folder, const std::regex& forbidden) {
  std::vector<std::string> hits;
  const fs::path root = fs::path(EXOMAP_SOURCE_DIR) / folder;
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

TEST(DependencyRuleTest, TheRuleDetectsAViolation) {
  // The scan itself must work: the server does include gRPC.
  EXPECT_THAT(ForbiddenIncludes("server", std::regex("grpcpp")), ::testing::Not(::testing::IsEmpty()));
}

}  // namespace
