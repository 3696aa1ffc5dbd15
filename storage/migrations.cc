#include "storage/migrations.h"

#include <chrono>
#include <string>

namespace exomap::storage {
namespace {

using core::Status;
using core::StatusOr;

// Migration 1: the data model (docs/architecture.md, docs/formats.md). Blob data is the last column of its row so that
// reading a blob's metadata never touches the overflow pages that hold its bytes.
constexpr const char* kMigration1 = R"sql(
CREATE TABLE upload_counter (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  last_seq INTEGER NOT NULL
);
INSERT INTO upload_counter (id, last_seq) VALUES (1, 0);
CREATE TABLE sessions (
  id TEXT PRIMARY KEY NOT NULL,
  upload_seq INTEGER NOT NULL UNIQUE,
  name TEXT NOT NULL,
  device TEXT NOT NULL,
  started_at_ms INTEGER NOT NULL,
  uploaded_at_ms INTEGER NOT NULL,
  state TEXT NOT NULL CHECK (state IN ('received', 'merging', 'merged', 'rejected',
                                       'rolled_back', 'disconnected')),
  reason TEXT NOT NULL DEFAULT '',
  cam_width INTEGER NOT NULL,
  cam_height INTEGER NOT NULL,
  cam_fx REAL NOT NULL,
  cam_fy REAL NOT NULL,
  cam_cx REAL NOT NULL,
  cam_cy REAL NOT NULL,
  cam_depth_scale REAL NOT NULL,
  cam_tx REAL NOT NULL, cam_ty REAL NOT NULL, cam_tz REAL NOT NULL,
  cam_qx REAL NOT NULL, cam_qy REAL NOT NULL, cam_qz REAL NOT NULL, cam_qw REAL NOT NULL,
  cam_stereo_baseline REAL NOT NULL,
  vertex_count INTEGER NOT NULL,
  edge_count INTEGER NOT NULL,
  keyframe_count INTEGER NOT NULL,
  blob_bytes INTEGER NOT NULL,
  content_digest TEXT NOT NULL
);
CREATE TABLE vertices (
  session_id TEXT NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  vertex_id INTEGER NOT NULL,
  ordinal INTEGER NOT NULL,
  timestamp REAL NOT NULL,
  tx REAL NOT NULL, ty REAL NOT NULL, tz REAL NOT NULL,
  qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL, qw REAL NOT NULL,
  label TEXT NOT NULL,
  PRIMARY KEY (session_id, vertex_id)
);
CREATE TABLE edges (
  session_id TEXT NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  ordinal INTEGER NOT NULL,
  from_vertex INTEGER NOT NULL,
  to_vertex INTEGER NOT NULL,
  tx REAL NOT NULL, ty REAL NOT NULL, tz REAL NOT NULL,
  qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL, qw REAL NOT NULL,
  information BLOB NOT NULL CHECK (length(information) = 288),
  kind TEXT NOT NULL CHECK (kind IN ('odometry', 'loop', 'inter_session')),
  PRIMARY KEY (session_id, ordinal),
  FOREIGN KEY (session_id, from_vertex) REFERENCES vertices(session_id, vertex_id)
    ON DELETE CASCADE,
  FOREIGN KEY (session_id, to_vertex) REFERENCES vertices(session_id, vertex_id)
    ON DELETE CASCADE
);
CREATE TABLE blobs (
  session_id TEXT NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  vertex_id INTEGER NOT NULL,
  kind TEXT NOT NULL CHECK (kind IN ('color', 'depth', 'right', 'cloud', 'orb', 'sift',
                                     'bow')),
  codec TEXT NOT NULL CHECK (codec IN ('raw', 'zlib')),
  size INTEGER NOT NULL,
  stored_size INTEGER NOT NULL,
  checksum TEXT NOT NULL,
  data BLOB NOT NULL,
  PRIMARY KEY (session_id, vertex_id, kind),
  FOREIGN KEY (session_id, vertex_id) REFERENCES vertices(session_id, vertex_id)
    ON DELETE CASCADE
);
)sql";

// Migration 2: deleting a session cascades through its vertices, and SQLite then looks up
// the edges that reference each vertex by endpoint. Without these indexes each lookup scans
// all edges, so a delete grew quadratically with the session's size.
constexpr const char* kMigration2 = R"sql(
CREATE INDEX edges_by_from ON edges (session_id, from_vertex);
CREATE INDEX edges_by_to ON edges (session_id, to_vertex);
)sql";

// Migration 3: map versions. Each version is a full snapshot (sessions, every vertex pose,
// inter-session edges), so rows grow with vertices x versions, and reading or restoring any
// version touches that version only. Sessions referenced by a version cannot be deleted
// (ON DELETE RESTRICT): DeleteSession refuses them with a reason before SQLite would. A
// version's rows hang off version_sessions, so deleting a version cascades through them.
// map_head.version is 0 before the first merge and has no foreign key for that reason.
constexpr const char* kMigration3 = R"sql(
CREATE TABLE map_versions (
  version INTEGER PRIMARY KEY CHECK (version > 0),
  merged_session TEXT NOT NULL REFERENCES sessions(id) ON DELETE RESTRICT,
  created_at_ms INTEGER NOT NULL,
  session_count INTEGER NOT NULL,
  vertex_count INTEGER NOT NULL
);
CREATE INDEX map_versions_by_session ON map_versions (merged_session);
CREATE TABLE map_head (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  version INTEGER NOT NULL CHECK (version >= 0)
);
INSERT INTO map_head (id, version) VALUES (1, 0);
CREATE TABLE version_sessions (
  version INTEGER NOT NULL REFERENCES map_versions(version) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  session_id TEXT NOT NULL REFERENCES sessions(id) ON DELETE RESTRICT,
  disconnected INTEGER NOT NULL CHECK (disconnected IN (0, 1)),
  PRIMARY KEY (version, position),
  UNIQUE (version, session_id)
);
CREATE INDEX version_sessions_by_session ON version_sessions (session_id);
CREATE TABLE vertex_poses (
  version INTEGER NOT NULL,
  session_id TEXT NOT NULL,
  vertex_id INTEGER NOT NULL,
  tx REAL NOT NULL, ty REAL NOT NULL, tz REAL NOT NULL,
  qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL, qw REAL NOT NULL,
  PRIMARY KEY (version, session_id, vertex_id),
  FOREIGN KEY (version, session_id) REFERENCES version_sessions(version, session_id)
    ON DELETE CASCADE
) WITHOUT ROWID;
CREATE TABLE inter_session_edges (
  version INTEGER NOT NULL,
  ordinal INTEGER NOT NULL,
  from_session TEXT NOT NULL,
  from_vertex INTEGER NOT NULL,
  to_session TEXT NOT NULL,
  to_vertex INTEGER NOT NULL,
  tx REAL NOT NULL, ty REAL NOT NULL, tz REAL NOT NULL,
  qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL, qw REAL NOT NULL,
  information BLOB NOT NULL CHECK (length(information) = 288),
  inliers INTEGER NOT NULL,
  PRIMARY KEY (version, ordinal),
  FOREIGN KEY (version, from_session) REFERENCES version_sessions(version, session_id)
    ON DELETE CASCADE,
  FOREIGN KEY (version, to_session) REFERENCES version_sessions(version, session_id)
    ON DELETE CASCADE
);
CREATE TABLE map_blobs (
  name TEXT PRIMARY KEY NOT NULL CHECK (length(name) > 0),
  codec TEXT NOT NULL CHECK (codec IN ('raw', 'zlib')),
  size INTEGER NOT NULL,
  checksum TEXT NOT NULL,
  data BLOB NOT NULL
);
)sql";

// Migration 4: version history and version blobs. A version records the head it was merged
// on (parent), so that after a rollback new versions branch off and the abandoned ones stay
// readable; versions committed before this migration were each merged on the one before.
// version_blobs holds each version's octrees, elevation map and roadmap (core/store/
// map_store.h names them), zlib-compressed with the size and SHA-256 of the original bytes.
// version_counter keeps the last number handed out, so numbers of deleted (abandoned)
// versions are never reused.
constexpr const char* kMigration4 = R"sql(
ALTER TABLE map_versions ADD COLUMN parent INTEGER NOT NULL DEFAULT 0
  CHECK (parent >= 0 AND parent < version);
UPDATE map_versions SET parent = version - 1;
CREATE INDEX map_versions_by_parent ON map_versions (parent);
CREATE TABLE version_counter (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  last_version INTEGER NOT NULL
);
INSERT INTO version_counter (id, last_version)
  SELECT 1, coalesce(max(version), 0) FROM map_versions;
CREATE TABLE version_blobs (
  version INTEGER NOT NULL REFERENCES map_versions(version) ON DELETE CASCADE,
  name TEXT NOT NULL CHECK (length(name) > 0),
  codec TEXT NOT NULL CHECK (codec IN ('raw', 'zlib')),
  size INTEGER NOT NULL,
  sha256 TEXT NOT NULL,
  data BLOB NOT NULL,
  PRIMARY KEY (version, name)
);
)sql";

// Migration 5: each session's volumetric submap (its octree and the poses it was built at,
// core/change/submap_placement.h), zlib-compressed with the size and SHA-256 of the original
// bytes; one row a session, deleted with it.
constexpr const char* kMigration5 = R"sql(
CREATE TABLE session_submaps (
  session_id TEXT PRIMARY KEY NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  codec TEXT NOT NULL CHECK (codec IN ('raw', 'zlib')),
  size INTEGER NOT NULL,
  sha256 TEXT NOT NULL,
  data BLOB NOT NULL
);
)sql";

// Migration 6: how many merges of a session in a row were cut off by exomapd stopping
// without ending them (a crash, a kill): a session whose merge crashes the daemon is
// rejected after a few restarts instead of crashing it at every start.
constexpr const char* kMigration6 = R"sql(
ALTER TABLE sessions ADD COLUMN interrupted_merges INTEGER NOT NULL DEFAULT 0;
)sql";

// Migration 7: automatic retries of rejected merges. retry_may_help marks a rejection the
// map could not yet explain (a later walk of the same places may let the session merge);
// automatic_retries counts the retries exomapd made of its own accord, against a budget.
constexpr const char* kMigration7 = R"sql(
ALTER TABLE sessions ADD COLUMN automatic_retries INTEGER NOT NULL DEFAULT 0;
ALTER TABLE sessions ADD COLUMN retry_may_help INTEGER NOT NULL DEFAULT 0
  CHECK (retry_may_help IN (0, 1));
)sql";

constexpr const char* kMigrations[] = {kMigration1, kMigration2, kMigration3, kMigration4,
                                       kMigration5, kMigration6, kMigration7};
static_assert(sizeof(kMigrations) / sizeof(kMigrations[0]) == kLatestSchemaVersion);

int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

Status ApplyOne(Db* db, int version) {
  Transaction txn(db);
  EXOMAP_RETURN_IF_ERROR(txn.status());
  if (version == 1) {
    EXOMAP_RETURN_IF_ERROR(
        db->Exec("CREATE TABLE schema_version (version INTEGER PRIMARY KEY, applied_at_ms INTEGER "
                 "NOT NULL)"));
  }
  Status status = db->Exec(kMigrations[version - 1]);
  if (!status.ok()) {
    return Status(status.code(),
                  "migration " + std::to_string(version) + " failed: " + status.message());
  }
  StatusOr<Stmt> record =
      db->Prepare("INSERT INTO schema_version (version, applied_at_ms) VALUES (?, ?)");
  if (!record.ok()) return record.status();
  record->Bind(1, int64_t{version}).Bind(2, NowMs());
  EXOMAP_RETURN_IF_ERROR(record->Run());
  return txn.Commit();
}

}  // namespace

StatusOr<int> SchemaVersion(Db* db) {
  StatusOr<int64_t> has_table = db->QueryInt(
      "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'schema_version'");
  if (!has_table.ok()) return has_table.status();
  if (*has_table == 0) {
    StatusOr<int64_t> tables = db->QueryInt("SELECT count(*) FROM sqlite_master");
    if (!tables.ok()) return tables.status();
    if (*tables != 0) {
      return core::FailedPrecondition(
          "the database has tables but no schema_version table: it is not an exomap store");
    }
    return 0;
  }
  StatusOr<int64_t> version = db->QueryInt("SELECT coalesce(max(version), 0) FROM schema_version");
  if (!version.ok()) return version.status();
  return static_cast<int>(*version);
}

Status MigrateTo(Db* db, int target) {
  if (target < 0 || target > kLatestSchemaVersion) {
    return core::InvalidArgument("no schema version " + std::to_string(target) +
                                 "; this build knows versions 1.." +
                                 std::to_string(kLatestSchemaVersion));
  }
  StatusOr<int> current = SchemaVersion(db);
  if (!current.ok()) return current.status();
  if (*current > kLatestSchemaVersion) {
    return core::FailedPrecondition(
        "the database is at schema version " + std::to_string(*current) +
        ", newer than this build knows (" + std::to_string(kLatestSchemaVersion) +
        "); run a newer exomapd or restore a backup made by this version");
  }
  if (*current > target) {
    return core::FailedPrecondition("the database is at schema version " +
                                    std::to_string(*current) + "; migrations move forward only");
  }
  for (int version = *current + 1; version <= target; ++version) {
    EXOMAP_RETURN_IF_ERROR(ApplyOne(db, version));
  }
  return Status::Ok();
}

}  // namespace exomap::storage
