// A database written by an older exomapd opens with today's code, data intact; one written
// by a newer exomapd is refused rather than damaged.

#include "storage/migrations.h"

#include <gtest/gtest.h>

#include "storage/blob_codec.h"
#include "storage/sqlite_store.h"
#include "tests/storage/store_test_util.h"

namespace exomap::storage {
namespace {

using core::StatusCode;

Db OpenRaw(const std::filesystem::path& path) {
  auto db = Db::Open(path.string(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, 1000);
  EXPECT_TRUE(db.ok()) << db.status().ToString();
  EXPECT_TRUE(db->Exec("PRAGMA foreign_keys = ON").ok());
  return std::move(db).value();
}

// Writes one session the way a schema-1 exomapd did, with raw SQL.
void WriteSchema1Session(Db* db, const std::string& id, const std::string& color) {
  const std::string sql =
      "UPDATE upload_counter SET last_seq = 1;"
      "INSERT INTO sessions VALUES ('" +
      id +
      "', 1, 'old walk', 'exo-1', 1600000000000, "
      "1600000001000, 'merged', '', 640, 480, 525, 525, 319.5, 239.5, 1000, 0, 0, 1.2, "
      "0, 0, 0, 1, 0, 2, 1, 1, " +
      std::to_string(color.size()) +
      ", 'digest1');"
      "INSERT INTO vertices VALUES ('" +
      id +
      "', 7, 0, 0.5, 1, 2, 3, 0, 0, 0, 1, 'hall');"
      "INSERT INTO vertices VALUES ('" +
      id +
      "', 8, 1, 1.5, 2, 2, 3, 0, 0, 0, 1, '');"
      "INSERT INTO edges VALUES ('" +
      id +
      "', 0, 7, 8, 1, 0, 0, 0, 0, 0, 1, zeroblob(288), "
      "'odometry');";
  ASSERT_TRUE(db->Exec(sql).ok());
  auto blob = db->Prepare("INSERT INTO blobs VALUES (?, 7, 'color', 'raw', ?, ?, ?, ?)");
  ASSERT_TRUE(blob.ok());
  blob->Bind(1, id).Bind(2, static_cast<int64_t>(color.size()));
  blob->Bind(3, static_cast<int64_t>(color.size())).Bind(4, Sha256Hex(color)).BindBlob(5, color);
  ASSERT_TRUE(blob->Run().ok());
}

TEST(MigrationsTest, Schema1DatabaseOpensWithDataIntact) {
  testing::TempDir dir;
  const auto path = dir.File("old.db");
  const std::string id = testing::SessionId(1);
  const std::string color = testing::RandomBytes(5000, 1);
  {
    Db db = OpenRaw(path);
    ASSERT_TRUE(MigrateTo(&db, 1).ok());
    ASSERT_EQ(*SchemaVersion(&db), 1);
    WriteSchema1Session(&db, id, color);
  }
  auto store = SqliteStore::Open(path);
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  EXPECT_EQ((*store)->schema_version(), kLatestSchemaVersion);
  auto header = (*store)->GetSessionHeader(id);
  ASSERT_TRUE(header.ok()) << header.status().ToString();
  EXPECT_EQ(header->name, "old walk");
  ASSERT_EQ(header->vertices.size(), 2u);
  EXPECT_EQ(header->vertices[0].id, 7);
  EXPECT_EQ(header->vertices[0].label, "hall");
  EXPECT_EQ(header->vertices[1].T_m_b.translation, Eigen::Vector3d(2, 2, 3));
  ASSERT_EQ(header->edges.size(), 1u);
  EXPECT_EQ(header->edges[0].to, 8);
  auto summary = (*store)->GetSessionSummary(id);
  ASSERT_TRUE(summary.ok());
  EXPECT_EQ(summary->state, core::SessionState::kMerged);
  auto blob = (*store)->GetBlob(id, 7, core::BlobKind::kColor);
  ASSERT_TRUE(blob.ok()) << blob.status().ToString();
  EXPECT_EQ(**blob, color);
  // Migration 2 added the edge endpoint indexes, and the store keeps working on top.
  EXPECT_EQ(testing::RawQueryInt(path,
                                 "SELECT count(*) FROM sqlite_master WHERE name IN "
                                 "('edges_by_from', 'edges_by_to')"),
            2);
  EXPECT_TRUE((*store)->DeleteSession(id).ok());
  EXPECT_EQ(testing::RawQueryInt(path, "SELECT count(*) FROM blobs"), 0);
}

// Migration 3 (map versions) on a schema-2 database: sessions intact, an empty map, and the
// new tables usable at once.
TEST(MigrationsTest, Schema2DatabaseGainsAnEmptyMapWithDataIntact) {
  testing::TempDir dir;
  const auto path = dir.File("v2.db");
  const std::string id = testing::SessionId(2);
  const std::string color = testing::RandomBytes(3000, 2);
  {
    Db db = OpenRaw(path);
    ASSERT_TRUE(MigrateTo(&db, 2).ok());
    ASSERT_EQ(*SchemaVersion(&db), 2);
    WriteSchema1Session(&db, id, color);  // the session tables did not change in 2
  }
  auto store = SqliteStore::Open(path);
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  EXPECT_EQ((*store)->schema_version(), kLatestSchemaVersion);
  EXPECT_EQ((*store)->GetSessionHeader(id)->vertices.size(), 2u);
  EXPECT_EQ(**(*store)->GetBlob(id, 7, core::BlobKind::kColor), color);
  auto head = (*store)->LoadHead();
  ASSERT_TRUE(head.ok()) << head.status().ToString();
  EXPECT_EQ(head->version, 0);
  EXPECT_TRUE(head->sessions.empty());

  core::MapState state;
  state.version = 1;
  state.sessions = {id};
  state.poses[{id, 7}].translation = {1, 2, 3};
  state.poses[{id, 8}].translation = {2, 2, 3};
  auto status = (*store)->CommitVersion(state, id, core::SessionState::kMerged, "");
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(*(*store)->LoadHead(), state);
  EXPECT_EQ((*store)->DeleteSession(id).code(), StatusCode::kFailedPrecondition);
}

// Migration 4 (version history, version blobs) on a schema-3 database with two committed
// versions: each old version's parent is the one before, both are on head's line, and
// rollback, numbering and version blobs work on top.
TEST(MigrationsTest, Schema3VersionsGainParentsAndBlobs) {
  testing::TempDir dir;
  const auto path = dir.File("v3.db");
  const std::string id = testing::SessionId(3);
  {
    Db db = OpenRaw(path);
    ASSERT_TRUE(MigrateTo(&db, 3).ok());
    WriteSchema1Session(&db, id, "png");
    ASSERT_TRUE(db.Exec("INSERT INTO map_versions VALUES (1, '" + id + "', 1, 1, 1);"
                        "INSERT INTO map_versions VALUES (2, '" + id + "', 2, 1, 2);"
                        "INSERT INTO version_sessions VALUES (1, 0, '" + id + "', 0);"
                        "INSERT INTO version_sessions VALUES (2, 0, '" + id + "', 0);"
                        "INSERT INTO vertex_poses VALUES (1, '" + id + "', 7, 1, 2, 3, 0, 0, 0, 1);"
                        "INSERT INTO vertex_poses VALUES (2, '" + id + "', 7, 1, 2, 4, 0, 0, 0, 1);"
                        "UPDATE map_head SET version = 2;")
                    .ok());
  }
  auto store = SqliteStore::Open(path);
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  auto versions = (*store)->ListVersions();
  ASSERT_TRUE(versions.ok()) << versions.status().ToString();
  ASSERT_EQ(versions->size(), 2u);
  EXPECT_EQ((*versions)[0].parent, 0);
  EXPECT_EQ((*versions)[1].parent, 1);
  EXPECT_TRUE((*versions)[0].active && (*versions)[1].active && (*versions)[1].is_head);
  EXPECT_EQ(*(*store)->NextVersionNumber(), 3);
  EXPECT_EQ((*store)->GetVersionBlob(2, "lifelong_octree").status().code(), StatusCode::kNotFound);
  ASSERT_TRUE((*store)->Rollback(1).ok());
  EXPECT_EQ((*store)->LoadHead()->poses.at({id, 7}).translation.z(), 3);
}

TEST(MigrationsTest, NewerDatabaseIsRefusedAndLeftUntouched) {
  testing::TempDir dir;
  const auto path = dir.File("new.db");
  {
    Db db = OpenRaw(path);
    ASSERT_TRUE(MigrateTo(&db, kLatestSchemaVersion).ok());
    ASSERT_TRUE(db.Exec("INSERT INTO schema_version VALUES (99, 0)").ok());
  }
  auto store = SqliteStore::Open(path);
  ASSERT_EQ(store.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(store.status().message().find("99"), std::string::npos) << store.status().message();
  EXPECT_EQ(testing::RawQueryInt(path, "SELECT max(version) FROM schema_version"), 99);
}

TEST(MigrationsTest, MigrationsMoveForwardOnly) {
  testing::TempDir dir;
  Db db = OpenRaw(dir.File("x.db"));
  ASSERT_TRUE(MigrateTo(&db, kLatestSchemaVersion).ok());
  EXPECT_TRUE(MigrateTo(&db, kLatestSchemaVersion).ok()) << "re-running is a no-op";
  EXPECT_EQ(MigrateTo(&db, 1).code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(MigrateTo(&db, kLatestSchemaVersion + 1).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(testing::RawQueryInt(dir.File("x.db"), "SELECT count(*) FROM schema_version"),
            kLatestSchemaVersion);
}

}  // namespace
}  // namespace exomap::storage
