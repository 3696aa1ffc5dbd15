#pragma once
// The history of map versions: each version records the head it was merged on (its
// parent), so the versions form a tree whose path from the head back to the empty map is
// "head's line". Rollback moves the head along that line; versions off it are abandoned but
// kept until a session only they hold is deleted. Callers hold the transaction or snapshot.

#include <cstdint>
#include <set>
#include <string>

#include "core/common/status.h"
#include "core/store/map_store.h"
#include "storage/sqlite_db.h"

namespace exomap::storage {

// The last version number handed out (deleted versions included), 0 before the first.
core::StatusOr<int64_t> ReadLastVersionNumber(Db* db);

// Records that `version` was handed out (called by the commit that stores it).
core::Status RecordVersionNumber(Db* db, int64_t version);

// The head and all its ancestors (empty before the first merge).
core::StatusOr<std::set<int64_t>> ReadHeadLine(Db* db);

// "versions 1–3 exist", "versions 1, 2, 5 exist", or "no version exists yet", for errors.
core::StatusOr<std::string> DescribeStoredVersions(Db* db);

// Moves the head to `to_version` and marks the sessions it drops rolled_back; see
// core::MapStore::Rollback for the contract.
core::StatusOr<core::RollbackResult> RollbackRows(Db* db, int64_t to_version);

// kFailedPrecondition ("session X is part of map version N; roll back to version M first")
// when a version on head's line holds session `id`; OK otherwise.
core::Status CheckSessionNotOnHeadLine(Db* db, const std::string& id);

// Deletes every (abandoned) version that holds session `id`, with their poses, edges and
// blobs; returns how many. Call after CheckSessionNotOnHeadLine.
core::StatusOr<int64_t> DeleteVersionsHolding(Db* db, const std::string& id);

}  // namespace exomap::storage
