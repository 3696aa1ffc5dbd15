#pragma once
// Rows of the session_submaps table: one volumetric submap a session (its octree and the
// poses it was built at), zlib-compressed with the size and SHA-256 of the original bytes
// and verified when read. Callers hold the transaction.

#include <string>

#include "core/common/status.h"
#include "storage/sqlite_db.h"

namespace exomap::storage {

// Inserts or replaces the submap of a stored session; kNotFound when there is no such
// session.
core::Status UpsertSubmap(Db* db, const std::string& session_id, const std::string& bytes);

// Reads and verifies a session's submap: kNotFound when it has none, kDataLoss (naming the
// session) when the bytes do not inflate or do not match their checksum.
core::StatusOr<std::string> ReadSubmap(Db* db, const std::string& session_id);

}  // namespace exomap::storage
