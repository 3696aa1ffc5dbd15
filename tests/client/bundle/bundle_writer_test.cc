// BundleWriter: a bundle written a keyframe at a time is WriteBundle's, byte for byte, and
// no failure or interruption leaves a folder that reads as a bundle.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <sstream>

#include "client/bundle/bundle.h"
#include "client/bundle/synthetic_bundle.h"
#include "tests/temp_dir.h"

namespace exomap::client {
namespace {

namespace fs = std::filesystem;
using core::StatusCode;
using ::testing::HasSubstr;

// Every regular file under dir, by its path relative to dir, with its bytes.
std::map<std::string, std::string> Files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    files[fs::relative(entry.path(), dir).generic_string()] = bytes.str();
  }
  return files;
}

fs::path Partial(const fs::path& dir) { return fs::path(dir.string() + ".partial"); }

// Nothing at dir or dir.partial reads as a bundle.
void ExpectNoBundle(const fs::path& dir) {
  EXPECT_FALSE(ReadBundle(dir).ok()) << dir;
  EXPECT_FALSE(ReadBundle(Partial(dir)).ok()) << Partial(dir);
}

class BundleWriterTest : public ::testing::Test {
 protected:
  exomap::testing::TempDir tmp_;
  const core::Session session_ = MakeSyntheticSession({});
};

TEST_F(BundleWriterTest, KeyframesOneAtATimeGiveWriteBundlesBytes) {
  const fs::path whole = tmp_.path() / "whole", streamed = tmp_.path() / "streamed";
  ASSERT_TRUE(WriteBundle(session_, whole).ok());
  fs::create_directories(streamed);  // an empty folder is written into
  auto writer = BundleWriter::Create(streamed);
  ASSERT_TRUE(writer.ok()) << writer.status().ToString();
  for (auto k = session_.keyframes.rbegin(); k != session_.keyframes.rend(); ++k) {
    ASSERT_TRUE((*writer)->AddKeyframe(*k).ok());
    EXPECT_FALSE(ReadBundle(streamed).ok()) << "a half-written bundle is readable";
  }
  EXPECT_EQ((*writer)->keyframes(), 5);
  core::Status finished = (*writer)->Finish(session_.header);
  ASSERT_TRUE(finished.ok()) << finished.ToString();
  EXPECT_EQ(Files(streamed), Files(whole));
  EXPECT_EQ(Files(whole).size(), 4u + 5 * 3);  // nothing of the writer's own is left
  EXPECT_FALSE(fs::exists(Partial(streamed)));
  EXPECT_TRUE(ReadBundle(streamed).ok());
}

TEST_F(BundleWriterTest, AbandonedWriterLeavesNothing) {
  const fs::path dir = tmp_.path() / "bundle";
  {
    auto writer = BundleWriter::Create(dir);
    ASSERT_TRUE(writer.ok());
    ASSERT_TRUE((*writer)->AddKeyframe(session_.keyframes[0]).ok());
    ASSERT_TRUE((*writer)->AddKeyframe(session_.keyframes[1]).ok());
  }  // e.g. the import failed: the writer goes without Finish
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_FALSE(fs::exists(Partial(dir)));
}

TEST_F(BundleWriterTest, WriteErrorMidwayNamesTheFileAndLeavesNothing) {
  const fs::path dir = tmp_.path() / "bundle";
  auto writer = BundleWriter::Create(dir);
  ASSERT_TRUE(writer.ok());
  ASSERT_TRUE((*writer)->AddKeyframe(session_.keyframes[0]).ok());
  // A folder where keyframe 1's colour image goes: its file cannot be opened.
  fs::create_directories(Partial(dir) / "keyframes/1/color.png");
  core::Status failed = (*writer)->AddKeyframe(session_.keyframes[1]);
  EXPECT_THAT(failed.message(), HasSubstr("bundle.partial/keyframes/1/color.png: cannot open"));
  ExpectNoBundle(dir);
  EXPECT_FALSE(fs::exists(Partial(dir)));
  EXPECT_EQ((*writer)->Finish(session_.header).code(), StatusCode::kFailedPrecondition);
  ExpectNoBundle(dir);
}

TEST_F(BundleWriterTest, WriteBundleFailingAtTheHeaderLeavesNothing) {
  core::Session s = session_;
  s.header.vertices.push_back(s.header.vertices.back());
  s.header.vertices.back().id = 5;  // a vertex without a keyframe
  const fs::path dir = tmp_.path() / "bundle";
  core::Status status = WriteBundle(s, dir);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("vertex 5: no keyframe was added for it"));
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_FALSE(fs::exists(Partial(dir)));
}

TEST_F(BundleWriterTest, KilledWriterLeavesNoBundleAndTheNextWriteClearsIt) {
  const fs::path dir = tmp_.path() / "bundle";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // adds keyframes, then dies as a killed process does: no destructor runs
    auto writer = BundleWriter::Create(dir);
    for (const core::Keyframe& k : session_.keyframes) {
      if (!writer.ok() || !(*writer)->AddKeyframe(k).ok()) _exit(1);
    }
    _exit(0);
  }
  int wstatus = 0;
  ASSERT_EQ(waitpid(child, &wstatus, 0), child);
  ASSERT_TRUE(WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0);
  ASSERT_TRUE(fs::exists(Partial(dir) / "keyframes/4/cloud.ply"));  // it got far
  ExpectNoBundle(dir);
  EXPECT_THAT(ReadBundle(Partial(dir)).status().message(), HasSubstr("session.yaml"));
  core::Status again = WriteBundle(session_, dir);
  ASSERT_TRUE(again.ok()) << again.ToString();
  EXPECT_TRUE(ReadBundle(dir).ok());
  EXPECT_FALSE(fs::exists(Partial(dir)));
}

TEST_F(BundleWriterTest, BadInputIsNamed) {
  const fs::path dir = tmp_.path() / "bundle";
  auto writer = BundleWriter::Create(dir);
  ASSERT_TRUE(writer.ok());
  ASSERT_TRUE((*writer)->AddKeyframe(session_.keyframes[2]).ok());
  EXPECT_THAT((*writer)->AddKeyframe(session_.keyframes[2]).message(),
              HasSubstr("keyframe 2: added twice"));
  core::Keyframe stray = session_.keyframes[0];
  stray.vertex_id = 9;
  ASSERT_TRUE((*writer)->AddKeyframe(stray).ok());
  core::SessionHeader only_2 = session_.header;
  only_2.vertices = {session_.header.vertices[2]};
  only_2.edges.clear();
  EXPECT_THAT((*writer)->Finish(only_2).message(),
              HasSubstr("keyframe 9: the header has no vertex 9"));
  ExpectNoBundle(dir);
  EXPECT_EQ((*writer)->AddKeyframe(session_.keyframes[3]).code(), StatusCode::kFailedPrecondition);
}

TEST_F(BundleWriterTest, RefusesWhatIsInTheWay) {
  const fs::path file = tmp_.path() / "file";
  std::ofstream(file) << "not a folder";
  auto on_file = BundleWriter::Create(file);
  EXPECT_EQ(on_file.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_THAT(on_file.status().message(), HasSubstr("file: is not a folder"));
  // A DIR.partial the writer did not make is the user's: it is not removed.
  const fs::path dir = tmp_.path() / "bundle";
  fs::create_directories(Partial(dir));
  std::ofstream(Partial(dir) / "notes.txt") << "mine";
  auto in_the_way = BundleWriter::Create(dir);
  EXPECT_EQ(in_the_way.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_THAT(in_the_way.status().message(), HasSubstr("bundle.partial: is in the way"));
  EXPECT_TRUE(fs::exists(Partial(dir) / "notes.txt"));
}

}  // namespace
}  // namespace exomap::client
