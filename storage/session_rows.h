#pragma once
// Rows of the sessions, vertices and edges tables. None of these functions reads blob data.
// Callers hold the transaction.

#include <cstdint>
#include <string>

#include "core/common/status.h"
#include "core/store/session_store.h"
#include "storage/sqlite_db.h"

namespace exomap::storage {

// Inserts the session row (with the next upload_seq), its vertices and edges, and fills
// `summary` with what was stored; blob_bytes starts at `blob_bytes`.
core::Status InsertSessionRows(Db* db, const core::SessionHeader& header,
                               int64_t keyframe_count, const std::string& content_digest,
                               int64_t uploaded_at_ms, int64_t blob_bytes,
                               core::SessionSummary* summary);

// Adds `delta` to a session's blob_bytes.
core::Status AddBlobBytes(Db* db, const std::string& session_id, int64_t delta);

// Returns one session's summary; kNotFound when absent.
core::StatusOr<core::SessionSummary> ReadSummary(Db* db, const std::string& id);

// Returns one session's header (calibration, vertices and edges in upload order).
core::StatusOr<core::SessionHeader> ReadHeader(Db* db, const std::string& id);

// Returns up to `limit` summaries with upload_seq > `after_seq`, in upload order.
core::StatusOr<std::vector<core::SessionSummary>> ReadSummariesAfter(Db* db, int64_t after_seq,
                                                                     int limit);

// Returns the rejected sessions with retry_may_help and fewer than `max_automatic_retries`
// automatic retries, in upload order.
core::StatusOr<std::vector<core::SessionSummary>> ReadSummariesToRetry(
    Db* db, int64_t max_automatic_retries);

// Returns true when the session has a vertex with this id.
core::StatusOr<bool> VertexExists(Db* db, const std::string& session_id, int64_t vertex_id);

}  // namespace exomap::storage
