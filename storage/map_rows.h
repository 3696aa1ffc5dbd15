#pragma once
// Rows of the map-version tables (map_versions, map_head, version_sessions, vertex_poses,
// inter_session_edges). Callers hold the transaction or read snapshot.

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/merge/map_state.h"
#include "core/store/map_store.h"
#include "storage/sqlite_db.h"

namespace exomap::storage {

// Checks a state before it is committed, without touching the database: version > 0,
// unique non-empty session ids including `merged_session`, poses, edges and disconnected
// sessions that name only the state's sessions, finite pose values. kInvalidArgument naming
// the offending item otherwise.
core::Status ValidateMapState(const core::MapState& state, const std::string& merged_session);

// What CommitVersion records besides the state.
struct VersionCommit {
  std::string merged_session;
  core::SessionState merged_session_state = core::SessionState::kMerged;
  std::string reason;
  int64_t created_at_ms = 0;
};

// Writes `state` as a new version, child of the current head, in the caller's transaction:
// kFailedPrecondition unless state.version is one more than the last number handed out; kNotFound when a session or vertex it names is not stored. On
// success the merged session has its new state and reason and head is state.version.
core::Status WriteMapVersion(Db* db, const core::MapState& state, const VersionCommit& commit);

// Returns the head version, 0 before the first commit.
core::StatusOr<int64_t> ReadMapHead(Db* db);

// Returns one committed version's state; kNotFound when there is no such version.
core::StatusOr<core::MapState> ReadMapVersion(Db* db, int64_t version);

// Returns every committed version in order: parent, is_head, active (on head's line) and
// blob names set.
core::StatusOr<std::vector<core::MapVersionInfo>> ReadVersionInfos(Db* db);

}  // namespace exomap::storage
