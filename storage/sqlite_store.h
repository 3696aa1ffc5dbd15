#pragma once
// The SQLite implementation of core::SessionStore and core::MapStore (see
// core/store/session_store.h and core/store/map_store.h).
//
// Threading: one write connection behind a mutex serialises all writes; reads go through a
// small pool of read-only connections, so in WAL mode they proceed while a write runs and
// each read sees only committed data. An in-memory database (":memory:") has no pool: reads
// share the write connection and its mutex.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/store/map_store.h"
#include "core/store/session_store.h"

namespace exomap::storage {

struct StoreOptions {
  int64_t blob_cache_bytes = 256ll << 20;  // upper bound of the blob cache
  int read_connections = 4;                // size of the read pool (at least 1 for a file)
  int busy_timeout_ms = 5000;              // how long a statement waits on a locked database
};

// Counters that let tests and benchmarks see what the store did.
struct StoreStats {
  int64_t blob_reads = 0;     // blobs read from the database
  int64_t cache_hits = 0;     // blobs served from the cache
  int64_t cache_bytes = 0;    // bytes held by the cache now
  int64_t db_pages_read = 0;  // database pages SQLite read from disk on all connections
};

// A session whose merge an earlier exomapd left unfinished (RecoverInterruptedMerges).
struct InterruptedMerge {
  std::string id;
  std::string name;
  int64_t interruptions = 0;  // its merges cut off in a row, the last one included
  bool rejected = false;      // true: given up (now rejected); false: back to received
};

// DeleteSession refuses (kFailedPrecondition) a session in state merging, checked in the
// delete's own transaction so that a merge starting meanwhile cannot lose its session.
// DeleteSession refuses (kFailedPrecondition, naming the versions and the version to roll
// back to) a session that a version on head's line holds. A session only abandoned versions
// hold (rolled back) is deleted together with those versions; the map at head is unchanged.
class SqliteStore : public core::SessionStore, public core::MapStore {
 public:
  // Opens (creating if needed) the database at `path` and migrates it to the newest schema.
  static core::StatusOr<std::unique_ptr<SqliteStore>> Open(const std::filesystem::path& path,
                                                           const StoreOptions& options = {});
  // The keyframes of a session for PutSessionFrom, each as PrepareKeyframe made it
  // (storage/prepared_keyframe.h): the next one, nullopt after the last, or an error (which
  // stores nothing).
  using PreparedSource = std::function<core::StatusOr<std::optional<std::string>>()>;

  // PutSession for a session too big to hold in memory: `header` and the prepared keyframes
  // `next` yields, each inserted before the next is read, so one keyframe is held at a time
  // (their checksums and compression were done by PrepareKeyframe, before the write lock).
  // All in one transaction, or nothing; the same id with the same digest returns the stored
  // summary (already_stored, `next` never called), another digest kAlreadyExists.
  // `keyframe_count` is stored as the session's count; `next` must yield that many.
  virtual core::StatusOr<core::PutSessionResult> PutSessionFrom(
      const core::SessionHeader& header, int64_t keyframe_count,
      const std::string& content_digest, const PreparedSource& next) = 0;
  // Returns the counters since Open.
  virtual StoreStats stats() const = 0;
  // Returns the schema version the database is at.
  virtual int schema_version() const = 0;
  // Empties the blob cache (readers keep the bytes they hold); later reads fill it again.
  virtual void DropBlobCache() = 0;
  // For every session left in state merging (its merge cut off by a crash or a kill; call
  // before any merge runs), in one transaction: counts one more interrupted merge, and puts
  // the session back to received, to be merged again, or, at `max_interruptions` in a row,
  // makes it rejected with a reason saying so. SetSessionState to any state but merging
  // clears the count (a merge that ended, a remerge, a merge stopped by a clean shutdown).
  virtual core::StatusOr<std::vector<InterruptedMerge>> RecoverInterruptedMerges(
      int64_t max_interruptions) = 0;
};

}  // namespace exomap::storage
