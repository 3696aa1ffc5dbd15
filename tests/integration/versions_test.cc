// Map versions end to end against a real exomapd and the real CLI: versions are listed
// after uploads, a rollback marks the later sessions rolled_back and survives a restart, a
// remerge brings a session back under a new version number, retraining the vocabulary
// re-indexes every keyframe and later uploads still merge, the delete policy holds, bad
// arguments get statuses a person can act on, and an exported octree after a rollback is
// byte-identical to the one exported when that version was head.

#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "client/exomap_client.h"
#include "core/io/ply.h"
#include "exomap/v1/map_service.grpc.pb.h"
#include "tests/integration/daemon_process.h"
#include "tests/integration/seeded_store.h"

namespace exomap::testing {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class VersionsTest : public ::testing::Test {
 protected:
  void SetUp() override { store_ = dir_.path() / "store" / "exomap.db"; }

  // Seeds the store with one version per seed (see seeded_store.h) and starts exomapd on it.
  std::vector<std::string> StartSeeded(const std::vector<int>& seeds) {
    std::vector<std::string> ids = SeedStore(store_, seeds);
    EXPECT_EQ(ids.size(), seeds.size());
    EXPECT_TRUE(daemon_.Start(store_)) << daemon_.error();
    return ids;
  }

  void StartEmpty() { ASSERT_TRUE(daemon_.Start(store_)) << daemon_.error(); }

  CommandResult Cli(std::vector<std::string> args) {
    args.insert(args.begin(), {"--server", daemon_.address()});
    return RunBinary("exomap", args);
  }

  // Generates a bundle from `seed`, uploads it, waits for its merge; returns the id. The
  // merge's outcome goes to *state when given.
  std::string UploadAndMerge(int seed, std::string* state = nullptr) {
    const auto bundle = dir_.path() / ("walk" + std::to_string(seed));
    CommandResult gen = RunBinary("exomap", {"bundle", "generate", bundle.string(), "--keyframes",
                                             "4", "--seed", std::to_string(seed)});
    EXPECT_EQ(gen.exit_code, 0) << gen.err;
    CommandResult up = Cli({"upload", bundle.string(), "--wait", "--json"});
    if (!state) EXPECT_EQ(up.exit_code, 0) << up.err;  // 1: rejected
    if (up.exit_code != 0 && up.out.empty()) return "";
    const json merge = json::parse(up.out);
    if (state) *state = merge["state"].get<std::string>() + " " + merge["reason"].get<std::string>();
    return merge["session_id"];
  }

  json Json(std::vector<std::string> args) {
    args.push_back("--json");
    CommandResult r = Cli(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? json::parse(r.out) : json();
  }

  std::string StateOf(const std::string& id) {
    return Json({"sessions", "show", id})["session"]["state"];
  }

  void Restart() {
    ASSERT_EQ(daemon_.Stop(SIGTERM), 0);
    ASSERT_TRUE(daemon_.Start(store_)) << daemon_.error();
  }

  TempDir dir_;
  std::filesystem::path store_;
  DaemonProcess daemon_;
};

TEST_F(VersionsTest, RollbackMarksLaterSessionsRolledBackAndSurvivesRestart) {
  const std::vector<std::string> ids = StartSeeded({7, 8, 9});
  ASSERT_EQ(ids.size(), 3u);
  const std::string a = ids[0], b = ids[1], c = ids[2];
  json listed = Json({"versions", "list"});
  ASSERT_EQ(listed["versions"].size(), 3u);
  EXPECT_EQ(listed["head"], 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(listed["versions"][i]["parent"], i);
    EXPECT_TRUE(listed["versions"][i]["active"].get<bool>());
  }
  EXPECT_EQ(listed["versions"][2]["merged_session"], c);

  json rolled = Json({"rollback", "--to", "1"});
  EXPECT_EQ(rolled["previous_head"], 3);
  EXPECT_EQ(rolled["head"], 1);
  EXPECT_EQ(rolled["rolled_back_sessions"], json({b, c}));
  EXPECT_EQ(StateOf(b), "rolled_back");
  EXPECT_EQ(StateOf(a), "merged");

  Restart();
  listed = Json({"versions", "list"});
  EXPECT_EQ(listed["head"], 1);
  ASSERT_EQ(listed["versions"].size(), 3u) << "rollback keeps the history";
  EXPECT_FALSE(listed["versions"][1]["active"].get<bool>());
  EXPECT_EQ(StateOf(c), "rolled_back");
  EXPECT_THAT(Json({"sessions", "show", c})["session"]["reason"].get<std::string>(),
              HasSubstr("rolled back to version 1"));
  client::ExomapClient client(daemon_.address());
  EXPECT_EQ(client.GetTrajectory(a)->map_version, 1);
  EXPECT_EQ(client.GetTrajectory(b).status().code(), core::StatusCode::kFailedPrecondition);

  CommandResult table = Cli({"versions", "list"});
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_THAT(table.out, HasSubstr("abandoned"));
  EXPECT_THAT(table.out, HasSubstr("head: version 1"));
}

TEST_F(VersionsTest, RemergeBringsARolledBackSessionBackUnderANewVersion) {
  const std::vector<std::string> ids = StartSeeded({7, 8, 9});
  ASSERT_EQ(ids.size(), 3u);
  const std::string b = ids[1];
  ASSERT_EQ(Cli({"rollback", "--to", "2"}).exit_code, 0);
  ASSERT_EQ(Cli({"rollback", "--to", "1"}).exit_code, 0);
  CommandResult refused = Cli({"sessions", "remerge", ids[0]});
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_THAT(refused.err, HasSubstr("only rolled_back or rejected"));

  json queued = Json({"sessions", "remerge", b});
  EXPECT_EQ(queued["session"]["state"], "received");
  client::ExomapClient client(daemon_.address());
  auto done = client.WatchSession(b);
  ASSERT_TRUE(done.ok()) << done.status().ToString();
  EXPECT_NE(StateOf(b), "rolled_back");
  ASSERT_NE(done->state, core::SessionState::kRejected) << "the merge itself refused: " << done->reason;
  EXPECT_EQ(done->map_version, 4) << "version numbers are never reused";
  json listed = Json({"versions", "list"});
  EXPECT_EQ(listed["head"], 4);
  EXPECT_EQ(listed["versions"][3]["parent"], 1) << "merged onto the head of the time";
}

TEST_F(VersionsTest, RetrainOnAnEmptyMapIsRefused) {
  StartEmpty();
  CommandResult empty = Cli({"vocabulary", "retrain"});
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_THAT(empty.err, HasSubstr("failed precondition"));
  EXPECT_THAT(empty.err, HasSubstr("nothing is merged yet"));
}

TEST_F(VersionsTest, RetrainReindexesEveryKeyframeAndSurvivesRestart) {
  StartSeeded({7, 8, 9});
  ASSERT_EQ(Cli({"rollback", "--to", "2"}).exit_code, 0);
  json retrained = Json({"vocabulary", "retrain"});
  EXPECT_GT(retrained["words"].get<int>(), 0);
  EXPECT_EQ(retrained["training_sessions"], 2) << "only the sessions on the head's line";
  EXPECT_EQ(retrained["keyframes_reindexed"], 12) << "the rolled-back session's too";
  EXPECT_EQ(retrained["keyframes_indexed"], 8);
  Restart();  // the daemon rebuilds its index from the re-indexed BoW blobs
  EXPECT_EQ(Json({"versions", "list"})["head"], 2);
  CommandResult text = Cli({"vocabulary", "retrain"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("re-indexed 12 keyframes"));
}

TEST_F(VersionsTest, UploadAfterRetrainStillMerges) {
  StartSeeded({7, 8});
  ASSERT_EQ(Cli({"vocabulary", "retrain"}).exit_code, 0);
  std::string outcome;
  UploadAndMerge(9, &outcome);
  EXPECT_THAT(outcome, ::testing::Not(HasSubstr("rejected")));
}

TEST_F(VersionsTest, DeletePolicyFollowsTheHeadsLine) {
  const std::string b = StartSeeded({7, 8}).at(1);
  CommandResult refused = Cli({"sessions", "delete", b});
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_THAT(refused.err, HasSubstr("is part of map version 2; roll back to version 1 first"));
  ASSERT_EQ(Cli({"rollback", "--to", "1"}).exit_code, 0);
  CommandResult deleted = Cli({"sessions", "delete", b});
  EXPECT_EQ(deleted.exit_code, 0) << deleted.err;
  json listed = Json({"versions", "list"});
  ASSERT_EQ(listed["versions"].size(), 1u) << "the abandoned version went with its session";
  EXPECT_EQ(listed["head"], 1);
}

TEST_F(VersionsTest, BadArgumentsGetActionableStatuses) {
  StartSeeded({7, 8});
  CommandResult unknown = Cli({"rollback", "--to", "7"});
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_THAT(unknown.err, HasSubstr("not found"));
  EXPECT_THAT(unknown.err, HasSubstr("no map version 7; versions 1\u20132 exist"));
  CommandResult same = Cli({"rollback", "--to", "2"});
  EXPECT_EQ(same.exit_code, 0) << same.err;
  EXPECT_THAT(same.out, HasSubstr("already the head"));
  EXPECT_EQ(Cli({"rollback", "--to", "-1"}).exit_code, 2) << "a usage error";

  CommandResult changes = Cli({"changes", "9", "--out", (dir_.path() / "c").string()});
  EXPECT_EQ(changes.exit_code, 1);
  EXPECT_THAT(changes.err, HasSubstr("no map version 9; versions 1\u20132 exist"));
  CommandResult remerge = Cli({"sessions", "remerge", "00000000-0000-4000-8000-00000000abcd"});
  EXPECT_EQ(remerge.exit_code, 1);
  EXPECT_THAT(remerge.err, HasSubstr("not found"));

  auto channel = grpc::CreateChannel(daemon_.address(), grpc::InsecureChannelCredentials());
  auto stub = v1::MapService::NewStub(channel);
  grpc::ClientContext context;
  auto reader = stub->ExportMap(&context, v1::ExportMapRequest());
  v1::MapChunk chunk;
  EXPECT_FALSE(reader->Read(&chunk));
  grpc::Status status = reader->Finish();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("EXPORT_FORMAT_OCTOMAP_BT"));

  ASSERT_EQ(Cli({"rollback", "--to", "0"}).exit_code, 0);
  CommandResult empty = Cli({"export", "octomap", (dir_.path() / "x.bt").string()});
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_THAT(empty.err, HasSubstr("the map is empty"));
  EXPECT_FALSE(std::filesystem::exists(dir_.path() / "x.bt")) << "no partial file is left";
}

// The rollback check with real merges: merge three sessions, roll back to version
// 1, and the exported octree is byte-identical to the one exported when version 1 was head,
// also after a restart.
TEST_F(VersionsTest, ExportAfterRollbackIsByteIdenticalToTheVersionsOwn) {
  StartEmpty();
  std::string outcome;
  UploadAndMerge(7, &outcome);
  // The first walk onto an empty map has nothing to be refused against, and every merged
  // version carries its octree: either going wrong is a regression, so it fails (it used to
  // skip, which hid exactly the regressions this test is for).
  ASSERT_FALSE(outcome.empty()) << "the upload of the first walk failed";
  ASSERT_THAT(outcome, ::testing::Not(::testing::StartsWith("rejected")))
      << "the merge refused the first walk onto an empty map";
  const auto at_v1 = dir_.path() / "v1.bt";
  CommandResult first = Cli({"export", "octomap", at_v1.string()});
  ASSERT_EQ(first.exit_code, 0) << "version 1 cannot be exported: " << first.err;
  EXPECT_THAT(first.out, HasSubstr("map version 1"));
  UploadAndMerge(8);
  UploadAndMerge(9);
  ASSERT_EQ(Cli({"rollback", "--to", "1"}).exit_code, 0);
  const auto after = dir_.path() / "after.bt";
  ASSERT_EQ(Cli({"export", "octomap", after.string()}).exit_code, 0);
  EXPECT_EQ(ReadFile(after), ReadFile(at_v1));
  Restart();
  const auto restarted = dir_.path() / "restarted.bt";
  ASSERT_EQ(Cli({"export", "octomap", restarted.string()}).exit_code, 0);
  EXPECT_EQ(ReadFile(restarted), ReadFile(at_v1));
}

// The same check on a seeded store (octree blobs written as a merge would): version 1
// exported while 3 is head equals the head export after rolling back to 1 and after a
// restart, and differs from version 3's.
TEST_F(VersionsTest, SeededExportAfterRollbackIsByteIdentical) {
  StartSeeded({7, 8, 9});
  auto export_to = [&](const std::string& name, std::vector<std::string> extra = {}) {
    const auto file = dir_.path() / name;
    std::vector<std::string> args = {"export", "octomap", file.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    CommandResult r = Cli(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return ReadFile(file);
  };
  const std::string v1 = export_to("v1.bt", {"--version", "1"});
  const std::string v3 = export_to("v3.bt");
  EXPECT_EQ(v1.rfind("# Octomap OcTree binary file", 0), 0u);
  EXPECT_NE(v1, v3);
  ASSERT_EQ(Cli({"rollback", "--to", "1"}).exit_code, 0);
  EXPECT_EQ(export_to("after.bt"), v1);
  Restart();
  EXPECT_EQ(export_to("restarted.bt"), v1);

  const auto cloud = dir_.path() / "map.ply";
  CommandResult written = Cli({"export", "cloud", cloud.string(), "--version", "3"});
  ASSERT_EQ(written.exit_code, 0) << written.err;
  auto parsed = core::ReadPly(cloud);
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  EXPECT_GT(parsed->points.size(), 100u);

  const auto changes = dir_.path() / "changes";
  json summary = Json({"changes", "2", "--out", changes.string()});
  EXPECT_EQ(summary["version"], 2);
  EXPECT_DOUBLE_EQ(summary["resolution"].get<double>(), 0.05);
  EXPECT_GT(summary["added_voxels"].get<int>(), 0);
  EXPECT_EQ(summary["removed_voxels"], 0);
  EXPECT_EQ(core::ReadPly(changes / "added.ply")->points.size(),
            summary["added_voxels"].get<size_t>());
  EXPECT_TRUE(core::ReadPly(changes / "removed.ply")->points.empty());
  client::ExomapClient client(daemon_.address());
  auto grpc_changes = client.GetChanges(2);
  ASSERT_TRUE(grpc_changes.ok()) << grpc_changes.status().ToString();
  EXPECT_EQ(grpc_changes->added.size(), summary["added_voxels"].get<size_t>());

  // --with-maps adds the lifelong maps around the merge: version 1's (its parent) and 2's.
  const auto with_maps = dir_.path() / "with_maps";
  ASSERT_EQ(Cli({"changes", "2", "--out", with_maps.string(), "--with-maps"}).exit_code, 0);
  const auto before = core::ReadPly(with_maps / "before.ply");
  const auto after = core::ReadPly(with_maps / "after.ply");
  ASSERT_TRUE(before.ok() && after.ok());
  auto v1_cloud = dir_.path() / "v1.ply";
  ASSERT_EQ(Cli({"export", "cloud", v1_cloud.string(), "--version", "1"}).exit_code, 0);
  EXPECT_EQ(before->points.size(), core::ReadPly(v1_cloud)->points.size());
  EXPECT_GT(after->points.size(), before->points.size()) << "version 2 only added";
}

// A version stored without octree blobs (merged before change detection) says so.
TEST_F(VersionsTest, VersionWithoutOctreeAnswersFailedPrecondition) {
  ASSERT_EQ(SeedStore(store_, {7}, /*with_octrees=*/false).size(), 1u);
  StartEmpty();
  CommandResult exported = Cli({"export", "cloud", (dir_.path() / "x.ply").string()});
  EXPECT_EQ(exported.exit_code, 1);
  EXPECT_THAT(exported.err, HasSubstr("map version 1 has no octree (merged before change "
                                      "detection existed)"));
  CommandResult changes = Cli({"changes", "0", "--out", (dir_.path() / "c").string()});
  EXPECT_EQ(changes.exit_code, 1);
  EXPECT_THAT(changes.err, HasSubstr("failed precondition"));
}

}  // namespace
}  // namespace exomap::testing
