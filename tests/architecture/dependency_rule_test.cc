// The layering of docs/architecture.md: core/ never includes gRPC, protobuf or SQLite;
// storage/ never includes gRPC or protobuf; the simulator sim/ is a tool on top of core/ (and
// the client's bundle writer) that never includes the server, the store or the tests.
// client/ never includes server/ (what both need is in api/), and api/ includes neither.
// Only api/ converts protos: outside it no function named ToProto/FromProto (or To...Proto)
// is defined, so a handler or a client call uses api/'s conversion instead of its own.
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

// Returns "file:line: text" for every line under `root` (sources of any folder but api/)
// that starts a definition or declaration of a proto conversion: a line beginning at column 0
// (the code's functions are not indented) naming ToProto, FromProto or To<Something>Proto
// followed by "(". Calls are indented or qualified (api::ToProto) and do not count.
std::vector<std::string> ConversionsDefinedUnder(const fs::path& root) {
  static const std::regex definition(R"(^[A-Za-z].*\b(ToProto|FromProto|To[A-Z]\w*Proto)\s*\()");
  std::vector<std::string> hits;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".h" && ext != ".cc") continue;
    std::ifstream in(entry.path());
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (std::regex_search(line, definition)) {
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

// A generated message or stub header.
const std::regex kGeneratedInclude(R"(\.pb\.h)");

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
  WriteSource(tree.path(), "client/generated.h", "#include \"exomap/v1/map_service.grpc.pb.h\"\n");
  EXPECT_THAT(ForbiddenIncludesUnder(tree.path(), kGeneratedInclude),
              ::testing::ElementsAre(::testing::HasSubstr("generated.h:1:")));
  WriteSource(tree.path(), "client/bad.cc", "#include \"client/exomap_client.h\"\n");
  EXPECT_THAT(ForbiddenIncludesUnder(tree.path(), kServerOrClientInclude),
              ::testing::ElementsAre(::testing::HasSubstr("bad.cc:1:")));
}

TEST(DependencyRuleTest, PublicClientHeadersIncludeNoGeneratedHeaders) {
  // client/*.h is what applications include; client/stubs.h is the library's own.
  std::vector<std::string> hits;
  for (const auto& entry : fs::directory_iterator(fs::path(EXOMAP_SOURCE_DIR) / "client")) {
    if (entry.path().extension() != ".h" || entry.path().filename() == "stubs.h") continue;
    exomap::testing::TempDir one;
    fs::copy_file(entry.path(), one.path() / entry.path().filename());
    for (std::string& hit : ForbiddenIncludesUnder(one.path(), kGeneratedInclude)) {
      hits.push_back(entry.path().filename().string() + " " + hit);
    }
  }
  EXPECT_THAT(hits, ::testing::IsEmpty());
}

TEST(DependencyRuleTest, OnlyApiConvertsProtos) {
  for (const char* folder : {"server", "client"}) {
    EXPECT_THAT(ConversionsDefinedUnder(fs::path(EXOMAP_SOURCE_DIR) / folder), ::testing::IsEmpty())
        << "move the conversion into api/";
  }
}

TEST(DependencyRuleTest, TheConversionRuleDetectsAViolation) {
  exomap::testing::TempDir tree;
  WriteSource(tree.path(), "server/ok.cc",
              "void Handle() {\n  api::ToProto(summary, response->mutable_session());\n"
              "  ToProto(e, out);\n}\n");
  EXPECT_THAT(ConversionsDefinedUnder(tree.path()), ::testing::IsEmpty());
  WriteSource(tree.path(), "server/bad.cc",
              "namespace {\nvoid ToProto(const core::Pose& in, v1::Pose* out) {\n}\n"
              "MapVersion FromProto(const v1::MapVersion& v);\n"
              "v1::Region ToRegionProto(const Eigen::Vector2d& min);\n}\n");
  EXPECT_THAT(ConversionsDefinedUnder(tree.path()),
              ::testing::ElementsAre(::testing::HasSubstr("bad.cc:2:"),
                                     ::testing::HasSubstr("bad.cc:4:"),
                                     ::testing::HasSubstr("bad.cc:5:")));
}

TEST(DependencyRuleTest, TheRuleDetectsAViolation) {
  // The scan itself must work: the server does include gRPC.
  EXPECT_THAT(ForbiddenIncludes("server", std::regex("grpcpp")), ::testing::Not(::testing::IsEmpty()));
}

}  // namespace
