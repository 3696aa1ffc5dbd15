// Map version history in the SQLite store: rollback moves the head back in one transaction
// and keeps every row, new merges branch off the head with fresh numbers, deleting follows
// the documented policy, version blobs come back byte for byte or not at all, and a
// vocabulary replaces the BoW vectors it was computed with atomically.

#include <gtest/gtest.h>

#include "storage/sqlite_store.h"
#include "tests/storage/store_test_util.h"

namespace exomap::storage {
namespace {

using core::MapState;
using core::SessionState;
using core::StatusCode;
using testing::SessionId;

std::unique_ptr<SqliteStore> OpenStore(const std::filesystem::path& path) {
  auto store = SqliteStore::Open(path);
  EXPECT_TRUE(store.ok()) << store.status().ToString();
  return store.ok() ? std::move(store).value() : nullptr;
}

// A state holding the listed sessions (1-based numbers), one pose per vertex depending on
// the version, so that two versions never compare equal.
MapState StateOf(const std::vector<core::Session>& all, const std::vector<int>& numbers,
                 int64_t version) {
  MapState state;
  state.version = version;
  for (int n : numbers) {
    const core::SessionHeader& h = all[n - 1].header;
    state.sessions.push_back(h.id);
    for (const core::Vertex& v : h.vertices) {
      core::Pose pose = v.T_m_b;
      pose.translation.z() += 0.25 * version;
      state.poses[{h.id, v.id}] = pose;
    }
  }
  return state;
}

class MapHistoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.File("map.db");
    store_ = OpenStore(path_);
    for (int i = 1; i <= 4; ++i) {
      sessions_.push_back(testing::MakeSession(SessionId(i), 3, 16, 0, i));
      ASSERT_TRUE(store_->PutSession(sessions_.back(), "digest" + std::to_string(i)).ok());
    }
  }

  // Commits versions 1..3, merging sessions 1, 2, 3 one after the other.
  void CommitThree() {
    for (int v = 1; v <= 3; ++v) Commit(StateOf(sessions_, Range(v), v), v);
  }

  void Commit(const MapState& state, int merged, std::map<std::string, std::string> blobs = {}) {
    auto status = store_->CommitVersion(state, SessionId(merged), SessionState::kMerged, "",
                                        blobs);
    ASSERT_TRUE(status.ok()) << status.ToString();
  }

  static std::vector<int> Range(int n) {
    std::vector<int> r;
    for (int i = 1; i <= n; ++i) r.push_back(i);
    return r;
  }

  SessionState StateOfSession(int n) { return store_->GetSessionSummary(SessionId(n))->state; }

  testing::TempDir dir_;
  std::filesystem::path path_;
  std::unique_ptr<SqliteStore> store_;
  std::vector<core::Session> sessions_;
};

TEST_F(MapHistoryTest, RollbackMovesHeadAndKeepsEverySessionAndVersion) {
  CommitThree();
  auto result = store_->Rollback(1);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_EQ(result->previous_head, 3);
  EXPECT_EQ(result->head, 1);
  EXPECT_EQ(result->rolled_back_sessions, (std::vector<std::string>{SessionId(2), SessionId(3)}));

  EXPECT_EQ(*store_->LoadHead(), StateOf(sessions_, {1}, 1));
  EXPECT_EQ(StateOfSession(1), SessionState::kMerged);
  for (int n : {2, 3}) {
    auto summary = store_->GetSessionSummary(SessionId(n));
    EXPECT_EQ(summary->state, SessionState::kRolledBack);
    EXPECT_EQ(summary->reason, "rolled back to version 1");
    EXPECT_EQ(store_->GetSessionHeader(SessionId(n))->vertices.size(), 3u) << "data kept";
  }
  EXPECT_EQ(*store_->LoadVersion(3), StateOf(sessions_, {1, 2, 3}, 3)) << "history kept";
  auto versions = store_->ListVersions();
  ASSERT_EQ(versions->size(), 3u);
  EXPECT_TRUE((*versions)[0].is_head && (*versions)[0].active);
  for (int i : {1, 2}) {
    EXPECT_FALSE((*versions)[i].is_head);
    EXPECT_FALSE((*versions)[i].active) << "version " << i + 1 << " was abandoned";
    EXPECT_EQ((*versions)[i].parent, i);
  }
}

TEST_F(MapHistoryTest, RollbackSurvivesReopen) {
  CommitThree();
  ASSERT_TRUE(store_->Rollback(2).ok());
  store_.reset();
  store_ = OpenStore(path_);
  EXPECT_EQ(store_->LoadHead()->version, 2);
  EXPECT_EQ(StateOfSession(3), SessionState::kRolledBack);
  EXPECT_EQ(StateOfSession(2), SessionState::kMerged);
}

TEST_F(MapHistoryTest, RollbackThatFailsChangesNothing) {
  CommitThree();
  testing::RawQueryInt(path_,
                       "CREATE TRIGGER fail_head BEFORE UPDATE ON map_head BEGIN "
                       "SELECT RAISE(ABORT, 'injected failure'); END");
  auto result = store_->Rollback(1);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.status().message().find("injected failure"), std::string::npos);
  EXPECT_EQ(store_->LoadHead()->version, 3);
  EXPECT_EQ(StateOfSession(2), SessionState::kMerged) << "session states rolled back too";
  EXPECT_EQ(StateOfSession(3), SessionState::kMerged);
}

TEST_F(MapHistoryTest, RollbackRestoresTheStatesTheVersionRecorded) {
  MapState v1 = StateOf(sessions_, {1}, 1);
  MapState v2 = StateOf(sessions_, {1, 2}, 2);
  v2.disconnected = {SessionId(2)};
  Commit(v1, 1);
  ASSERT_TRUE(
      store_->CommitVersion(v2, SessionId(2), SessionState::kDisconnected, "no chain").ok());
  Commit(StateOf(sessions_, {1, 2, 3}, 3), 3);  // session 3 linked session 2 to the map
  ASSERT_TRUE(store_->SetSessionState(SessionId(2), SessionState::kMerged, "").ok());
  ASSERT_TRUE(store_->Rollback(2).ok());
  EXPECT_EQ(StateOfSession(2), SessionState::kDisconnected);
  EXPECT_EQ(StateOfSession(3), SessionState::kRolledBack);
}

TEST_F(MapHistoryTest, RollbackArgumentsAreCheckedWithActionableMessages) {
  CommitThree();
  auto noop = store_->Rollback(3);
  ASSERT_TRUE(noop.ok()) << "rolling back to the head is a no-op";
  EXPECT_TRUE(noop->rolled_back_sessions.empty());
  auto unknown = store_->Rollback(7);
  ASSERT_EQ(unknown.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(unknown.status().message(), "no map version 7; versions 1\u20133 exist");
  EXPECT_EQ(store_->Rollback(-1).status().code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE(store_->Rollback(1).ok());
  auto abandoned = store_->Rollback(3);
  ASSERT_EQ(abandoned.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(abandoned.status().message().find("abandoned"), std::string::npos);
  EXPECT_EQ(store_->LoadHead()->version, 1);
}

TEST_F(MapHistoryTest, RollbackToZeroEmptiesTheMap) {
  CommitThree();
  auto result = store_->Rollback(0);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_EQ(result->rolled_back_sessions.size(), 3u);
  EXPECT_EQ(*store_->LoadHead(), MapState{});
  EXPECT_EQ(StateOfSession(1), SessionState::kRolledBack);
  EXPECT_EQ(*store_->NextVersionNumber(), 4);
}

TEST_F(MapHistoryTest, MergesAfterARollbackBranchOffTheHeadWithNewNumbers) {
  CommitThree();
  ASSERT_TRUE(store_->Rollback(1).ok());
  EXPECT_EQ(*store_->NextVersionNumber(), 4);
  auto reused = store_->CommitVersion(StateOf(sessions_, {1, 4}, 2), SessionId(4),
                                      SessionState::kMerged, "");
  ASSERT_EQ(reused.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(reused.message().find("next must be 4"), std::string::npos) << reused.message();
  Commit(StateOf(sessions_, {1, 4}, 4), 4);

  auto versions = store_->ListVersions();
  ASSERT_EQ(versions->size(), 4u);
  const core::MapVersionInfo& v4 = versions->back();
  EXPECT_EQ(v4.parent, 1);
  EXPECT_TRUE(v4.is_head && v4.active);
  EXPECT_TRUE((*versions)[0].active);
  EXPECT_FALSE((*versions)[1].active);
  EXPECT_FALSE((*versions)[2].active);
  EXPECT_EQ(StateOfSession(3), SessionState::kRolledBack) << "the new merge does not revive it";
  ASSERT_TRUE(store_->Rollback(1).ok()) << "an ancestor of the new head";
}

TEST_F(MapHistoryTest, DeletePolicyRefusesHeadLineAndDropsAbandonedVersions) {
  CommitThree();
  auto refused = store_->DeleteSession(SessionId(2));
  ASSERT_EQ(refused.code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(refused.message(), "session " + SessionId(2) +
                                   " is part of map versions 2..3; roll back to version 1 "
                                   "first, then delete it");
  ASSERT_TRUE(store_->Rollback(2).ok());
  Commit(StateOf(sessions_, {1, 2, 4}, 4), 4);  // branch: 1 - 2 - 4, abandoned 3

  auto deleted = store_->DeleteSession(SessionId(3));
  ASSERT_TRUE(deleted.ok()) << deleted.ToString();
  EXPECT_EQ(store_->GetSessionSummary(SessionId(3)).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(store_->LoadVersion(3).status().code(), StatusCode::kNotFound);
  auto versions = store_->ListVersions();
  ASSERT_EQ(versions->size(), 3u);
  EXPECT_EQ(versions->back().version, 4);
  EXPECT_EQ(*store_->LoadHead(), StateOf(sessions_, {1, 2, 4}, 4));
  EXPECT_EQ(testing::RawQueryInt(path_, "SELECT count(*) FROM vertex_poses WHERE version = 3"), 0);

  // Deleting the newest version's session does not free its number for reuse.
  ASSERT_TRUE(store_->Rollback(2).ok());
  ASSERT_TRUE(store_->DeleteSession(SessionId(4)).ok());
  EXPECT_EQ(store_->ListVersions()->back().version, 2);
  EXPECT_EQ(*store_->NextVersionNumber(), 5);
}

TEST_F(MapHistoryTest, VersionBlobsRoundTripAndCorruptionIsDataLoss) {
  const std::string octree = testing::RandomBytes(300000, 5);
  const std::string added(70000, 'a');  // compressible
  Commit(StateOf(sessions_, {1}, 1), 1,
         {{core::kLifelongOctreeBlob, octree}, {core::kAddedOctreeBlob, added},
          {core::kRemovedOctreeBlob, ""}});
  Commit(StateOf(sessions_, {1, 2}, 2), 2);
  EXPECT_EQ(*store_->GetVersionBlob(1, core::kLifelongOctreeBlob), octree);
  EXPECT_EQ(*store_->GetVersionBlob(1, core::kAddedOctreeBlob), added);
  EXPECT_EQ(*store_->GetVersionBlob(1, core::kRemovedOctreeBlob), "");
  auto absent = store_->GetVersionBlob(2, core::kLifelongOctreeBlob);
  ASSERT_EQ(absent.status().code(), StatusCode::kNotFound);
  EXPECT_NE(absent.status().message().find("map version 2 has no blob"), std::string::npos);
  EXPECT_EQ(store_->GetVersionBlob(9, core::kLifelongOctreeBlob).status().message(),
            "no map version 9");
  auto versions = store_->ListVersions();
  EXPECT_EQ((*versions)[0].blob_names,
            (std::vector<std::string>{"added_octree", "lifelong_octree", "removed_octree"}));
  EXPECT_TRUE((*versions)[1].blob_names.empty());
  EXPECT_LT(testing::RawQueryInt(path_, "SELECT length(data) FROM version_blobs WHERE name = "
                                        "'added_octree'"),
            1000) << "stored compressed";

  testing::RawQueryInt(path_, "UPDATE version_blobs SET sha256 = 'x' || substr(sha256, 2) "
                              "WHERE name = 'lifelong_octree'");
  auto corrupt = store_->GetVersionBlob(1, core::kLifelongOctreeBlob);
  ASSERT_EQ(corrupt.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(corrupt.status().message().find("lifelong_octree"), std::string::npos);
}

TEST_F(MapHistoryTest, AFailedCommitStoresNoBlobs) {
  Commit(StateOf(sessions_, {1}, 1), 1);
  auto status = store_->CommitVersion(StateOf(sessions_, {1}, 1), SessionId(1),
                                      SessionState::kMerged, "", {{"lifelong_octree", "x"}});
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(testing::RawQueryInt(path_, "SELECT count(*) FROM version_blobs"), 0);
  EXPECT_EQ(store_->CommitVersion(StateOf(sessions_, {1, 2}, 2), SessionId(2),
                                  SessionState::kMerged, "", {{"", "x"}})
                .code(),
            StatusCode::kInvalidArgument);
}

TEST_F(MapHistoryTest, ReplaceVocabularyWritesEveryBowBlobOrNone) {
  const core::Vertex& a = sessions_[0].header.vertices[0];
  const core::Vertex& b = sessions_[1].header.vertices[2];
  ASSERT_TRUE(store_->PutMapBlob("vocabulary", "old words").ok());
  ASSERT_TRUE(store_->PutBlob(SessionId(1), a.id, core::BlobKind::kBowVector, "old a").ok());
  ASSERT_EQ(**store_->GetBlob(SessionId(1), a.id, core::BlobKind::kBowVector), "old a");

  auto bad = store_->ReplaceVocabulary(
      "vocabulary", "new words", {{SessionId(1), a.id, "new a"}, {SessionId(2), 9999, "x"}});
  ASSERT_EQ(bad.code(), StatusCode::kNotFound);
  EXPECT_EQ(*store_->GetMapBlob("vocabulary"), "old words");
  EXPECT_EQ(**store_->GetBlob(SessionId(1), a.id, core::BlobKind::kBowVector), "old a");

  auto ok = store_->ReplaceVocabulary(
      "vocabulary", "new words", {{SessionId(1), a.id, "new a"}, {SessionId(2), b.id, "new b"}});
  ASSERT_TRUE(ok.ok()) << ok.ToString();
  EXPECT_EQ(*store_->GetMapBlob("vocabulary"), "new words");
  EXPECT_EQ(**store_->GetBlob(SessionId(1), a.id, core::BlobKind::kBowVector), "new a")
      << "the cached old vector must not be served";
  EXPECT_EQ(**store_->GetBlob(SessionId(2), b.id, core::BlobKind::kBowVector), "new b");
}

}  // namespace
}  // namespace exomap::storage
