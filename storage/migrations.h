#pragma once
// The schema, as numbered migrations that only move forward. Each runs in its own
// transaction and records its number in the schema_version table.

#include "core/common/status.h"
#include "storage/sqlite_db.h"

namespace exomap::storage {

// The newest schema this code knows.
inline constexpr int kLatestSchemaVersion = 7;

// Returns the schema version of `db` (0 for an empty database).
core::StatusOr<int> SchemaVersion(Db* db);

// Applies migrations up to `target`. Refuses (kFailedPrecondition) a database newer than
// this code or a target below the current version; leaves the database at the last
// migration that committed when one fails.
core::Status MigrateTo(Db* db, int target);

}  // namespace exomap::storage
