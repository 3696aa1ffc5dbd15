#include "storage/sqlite_store.h"

#include <atomic>
#include <charconv>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <vector>

#include "core/store/cloud_blob.h"
#include "storage/blob_cache.h"
#include "storage/blob_codec.h"
#include "storage/blob_rows.h"
#include "storage/map_blob_rows.h"
#include "storage/map_rows.h"
#include "storage/migrations.h"
#include "storage/prepared_keyframe.h"
#include "storage/session_rows.h"
#include "storage/sqlite_db.h"
#include "storage/submap_rows.h"
#include "storage/version_blob_rows.h"
#include "storage/version_history.h"

namespace exomap::storage {
namespace {

using core::BlobKind;
using core::Status;
using core::StatusOr;

constexpr int kDefaultPageSize = 100;
constexpr int kMaxPageSize = 1000;

int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Cache keys are length-prefixed so that one session's prefix never matches another's.
std::string SessionKeyPrefix(const std::string& session_id) {
  return std::to_string(session_id.size()) + ":" + session_id + "/";
}

std::string BlobKey(const std::string& session_id, int64_t vertex_id, BlobKind kind) {
  return SessionKeyPrefix(session_id) + std::to_string(vertex_id) + "/" + core::BlobKindName(kind);
}

StatusOr<int64_t> ParsePageToken(const std::string& token) {
  if (token.empty()) return int64_t{0};
  int64_t seq = 0;
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, seq);
  if (ec != std::errc() || ptr != end || seq <= 0 || token[0] == '+') {
    return core::InvalidArgument("malformed page token '" + token +
                                 "'; pass the next_page_token of the previous page, or an "
                                 "empty token for the first page");
  }
  return seq;
}

// Read-only connections handed out one per caller.
class ReadPool {
 public:
  void Add(Db db) {
    all_.push_back(std::make_unique<Db>(std::move(db)));
    free_.push_back(all_.back().get());
  }
  bool empty() const { return all_.empty(); }
  const std::vector<std::unique_ptr<Db>>& all() const { return all_; }

  Db* Acquire() {
    std::unique_lock<std::mutex> lock(mutex_);
    available_.wait(lock, [this] { return !free_.empty(); });
    Db* db = free_.back();
    free_.pop_back();
    return db;
  }
  void Release(Db* db) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      free_.push_back(db);
    }
    available_.notify_one();
  }

 private:
  std::vector<std::unique_ptr<Db>> all_;  // fixed after Open
  std::mutex mutex_;
  std::condition_variable available_;
  std::vector<Db*> free_;
};

Status Configure(Db* db, bool writer, bool in_memory) {
  EXOMAP_RETURN_IF_ERROR(db->Exec("PRAGMA foreign_keys = ON"));
  if (!writer) return db->Exec("PRAGMA query_only = ON");
  StatusOr<std::string> mode = db->QueryText("PRAGMA journal_mode = WAL");
  if (!mode.ok()) return mode.status();
  if (!in_memory && *mode != "wal") {
    return core::FailedPrecondition("the database refused WAL mode (journal_mode is '" + *mode +
                                    "'); is it on a filesystem without shared memory?");
  }
  // FULL: a commit returns only after the WAL is synced, so an acknowledged upload survives
  // a power cut (NORMAL could lose the last commits).
  return db->Exec("PRAGMA synchronous = FULL");
}

class SqliteStoreImpl : public SqliteStore {
 public:
  SqliteStoreImpl(Db writer, int schema_version, const StoreOptions& options)
      : writer_(std::move(writer)),
        schema_version_(schema_version),
        cache_(options.blob_cache_bytes) {}

  ReadPool* pool() { return &pool_; }

  // In a write transaction: the stored result when session `id` is stored with
  // `content_digest` already, none when it is not stored, kAlreadyExists for other content.
  StatusOr<std::optional<core::PutSessionResult>> StoredAlready(const std::string& id,
                                                                const std::string& content_digest) {
    StatusOr<core::SessionSummary> existing = ReadSummary(&writer_, id);
    if (existing.ok()) {
      if (existing->content_digest != content_digest) {
        return core::AlreadyExists("session " + id +
                                   " is already stored with different content (digest " +
                                   existing->content_digest + "); upload it under a new id");
      }
      return std::optional<core::PutSessionResult>(
          core::PutSessionResult{std::move(existing).value(), true});
    }
    if (existing.status().code() != core::StatusCode::kNotFound) return existing.status();
    return std::optional<core::PutSessionResult>();
  }

  StatusOr<core::PutSessionResult> PutSession(const core::Session& session,
                                              const std::string& content_digest) override;
  // The one transaction of both puts: unless the same content is stored already, inserts
  // the session's rows, then lets insert_blobs add its blobs and return their stored bytes.
  StatusOr<core::PutSessionResult> PutSessionRows(
      const core::SessionHeader& header, int64_t keyframe_count, const std::string& content_digest,
      const std::function<StatusOr<int64_t>(Db* writer)>& insert_blobs);
  StatusOr<core::PutSessionResult> PutSessionFrom(const core::SessionHeader& header,
                                                  int64_t keyframe_count,
                                                  const std::string& content_digest,
                                                  const PreparedSource& next) override;
  StatusOr<core::SessionSummary> GetSessionSummary(const std::string& id) override {
    return WithReader([&](Db* db) { return ReadSummary(db, id); });
  }
  StatusOr<core::SessionHeader> GetSessionHeader(const std::string& id) override {
    return WithReader([&](Db* db) -> StatusOr<core::SessionHeader> {
      Transaction snapshot(db, "BEGIN");  // one snapshot for the session, vertex, edge reads
      if (!snapshot.status().ok()) return snapshot.status();
      return ReadHeader(db, id);
    });
  }
  StatusOr<core::SessionPage> ListSessions(int page_size, const std::string& page_token) override;
  Status DeleteSession(const std::string& id) override;
  Status SetSessionState(const std::string& id, core::SessionState state,
                         const std::string& reason) override;
  Status RecordRejection(const std::string& id, const std::string& reason,
                         bool retry_may_help) override;
  StatusOr<std::vector<core::SessionSummary>> ListSessionsToRetry(
      int64_t max_automatic_retries) override {
    return WithReader([&](Db* db) { return ReadSummariesToRetry(db, max_automatic_retries); });
  }
  Status StartAutomaticRetry(const std::string& id, const std::string& reason) override;
  StatusOr<std::shared_ptr<const std::string>> GetBlob(const std::string& session_id,
                                                       int64_t vertex_id, BlobKind kind) override;
  Status PutBlob(const std::string& session_id, int64_t vertex_id, BlobKind kind,
                 const std::string& bytes) override;
  Status PutSubmap(const std::string& session_id, const std::string& bytes) override {
    std::lock_guard<std::mutex> lock(write_mutex_);
    return UpsertSubmap(&writer_, session_id, bytes);
  }
  StatusOr<std::string> GetSubmap(const std::string& session_id) override {
    return WithReader([&](Db* db) { return ReadSubmap(db, session_id); });
  }
  StatusOr<core::MapState> LoadHead() override;
  StatusOr<core::MapState> LoadVersion(int64_t version) override {
    return WithReader([&](Db* db) -> StatusOr<core::MapState> {
      Transaction snapshot(db, "BEGIN");  // one snapshot for all of the version's rows
      if (!snapshot.status().ok()) return snapshot.status();
      return ReadMapVersion(db, version);
    });
  }
  Status CommitVersion(const core::MapState& state, const std::string& merged_session,
                       core::SessionState merged_session_state, const std::string& reason,
                       const std::map<std::string, std::string>& blobs) override;
  StatusOr<int64_t> NextVersionNumber() override {
    StatusOr<int64_t> newest = WithReader([&](Db* db) { return ReadLastVersionNumber(db); });
    if (!newest.ok()) return newest.status();
    return *newest + 1;
  }
  StatusOr<std::string> GetVersionBlob(int64_t version, const std::string& name) override {
    return WithReader([&](Db* db) { return ReadVersionBlob(db, version, name); });
  }
  StatusOr<core::RollbackResult> Rollback(int64_t to_version) override;
  Status ReplaceVocabulary(const std::string& name, const std::string& vocabulary,
                           const std::vector<core::KeyframeBowBlob>& bows) override;
  StatusOr<std::vector<core::MapVersionInfo>> ListVersions() override {
    return WithReader([&](Db* db) -> StatusOr<std::vector<core::MapVersionInfo>> {
      Transaction snapshot(db, "BEGIN");  // head, history and blob names from one snapshot
      if (!snapshot.status().ok()) return snapshot.status();
      return ReadVersionInfos(db);
    });
  }
  StatusOr<std::string> GetMapBlob(const std::string& name) override {
    return WithReader([&](Db* db) { return ReadMapBlob(db, name); });
  }
  Status PutMapBlob(const std::string& name, const std::string& bytes) override {
    std::lock_guard<std::mutex> lock(write_mutex_);
    return UpsertMapBlob(&writer_, name, bytes);
  }
  StoreStats stats() const override;
  void DropBlobCache() override { cache_.ErasePrefix(""); }
  StatusOr<std::vector<InterruptedMerge>> RecoverInterruptedMerges(
      int64_t max_interruptions) override;
  int schema_version() const override { return schema_version_; }

 private:
  // Runs `read(Db*)` on a pooled read connection (or the writer for an in-memory store).
  template <typename F>
  auto WithReader(F&& read) -> decltype(read(nullptr)) {
    if (pool_.empty()) {
      std::lock_guard<std::mutex> lock(write_mutex_);
      return read(&writer_);
    }
    Db* db = pool_.Acquire();
    auto result = read(db);
    pool_.Release(db);
    return result;
  }

  std::mutex write_mutex_;  // guards writer_
  Db writer_;
  ReadPool pool_;
  const int schema_version_;
  BlobCache cache_;
  std::atomic<int64_t> blob_reads_{0};
  std::atomic<int64_t> cache_hits_{0};
};

StatusOr<core::PutSessionResult> SqliteStoreImpl::PutSessionRows(
    const core::SessionHeader& header, int64_t keyframe_count, const std::string& content_digest,
    const std::function<StatusOr<int64_t>(Db* writer)>& insert_blobs) {
  const std::string& id = header.id;
  if (id.empty()) return core::InvalidArgument("the session has no id");
  if (content_digest.empty()) return core::InvalidArgument("the content digest is empty");
  std::lock_guard<std::mutex> lock(write_mutex_);
  Transaction txn(&writer_);
  EXOMAP_RETURN_IF_ERROR(txn.status());
  StatusOr<std::optional<core::PutSessionResult>> existing = StoredAlready(id, content_digest);
  if (!existing.ok()) return existing.status();
  if (*existing) return std::move(**existing);

  core::PutSessionResult result;
  EXOMAP_RETURN_IF_ERROR(InsertSessionRows(&writer_, header, keyframe_count, content_digest,
                                           NowMs(), 0, &result.summary));
  StatusOr<int64_t> blob_bytes = insert_blobs(&writer_);
  if (!blob_bytes.ok()) return blob_bytes.status();
  EXOMAP_RETURN_IF_ERROR(AddBlobBytes(&writer_, id, *blob_bytes));
  result.summary.blob_bytes = *blob_bytes;
  EXOMAP_RETURN_IF_ERROR(txn.Commit());
  return result;
}

StatusOr<core::PutSessionResult> SqliteStoreImpl::PutSession(const core::Session& session,
                                                             const std::string& content_digest) {
  // Checksums and compression run before taking the write lock, so that concurrent uploads
  // hold it only for the inserts.
  std::vector<EncodedBlob> blobs;
  int64_t blob_bytes = 0;
  for (const core::Keyframe& k : session.keyframes) {
    EXOMAP_RETURN_IF_ERROR(EncodeKeyframe(k, &blobs, &blob_bytes));
  }
  return PutSessionRows(session.header, static_cast<int64_t>(session.keyframes.size()),
                        content_digest, [&](Db* writer) -> StatusOr<int64_t> {
                          for (const EncodedBlob& blob : blobs) {
                            EXOMAP_RETURN_IF_ERROR(InsertBlob(writer, session.header.id, blob));
                          }
                          return blob_bytes;
                        });
}

StatusOr<core::PutSessionResult> SqliteStoreImpl::PutSessionFrom(const core::SessionHeader& header,
                                                                 int64_t keyframe_count,
                                                                 const std::string& content_digest,
                                                                 const PreparedSource& next) {
  return PutSessionRows(
      header, keyframe_count, content_digest, [&](Db* writer) -> StatusOr<int64_t> {
        int64_t blob_bytes = 0;
        for (int64_t i = 0; i < keyframe_count; ++i) {
          StatusOr<std::optional<std::string>> prepared = next();
          if (!prepared.ok()) return prepared.status();
          if (!*prepared)
            return core::Internal("the upload yielded fewer keyframes than it counted");
          StatusOr<std::vector<EncodedBlob>> blobs = ParsePreparedKeyframe(**prepared);
          if (!blobs.ok()) return blobs.status();
          for (const EncodedBlob& blob : *blobs) {
            blob_bytes += static_cast<int64_t>(blob.stored().size());
            EXOMAP_RETURN_IF_ERROR(InsertBlob(writer, header.id, blob));
          }
        }
        StatusOr<std::optional<std::string>> extra = next();
        if (!extra.ok()) return extra.status();
        if (*extra) return core::Internal("the upload yielded more keyframes than it counted");
        return blob_bytes;
      });
}

StatusOr<core::SessionPage> SqliteStoreImpl::ListSessions(int page_size,
                                                          const std::string& page_token) {
  if (page_size < 0) {
    return core::InvalidArgument("page_size must not be negative (0 means the default)");
  }
  if (page_size == 0) page_size = kDefaultPageSize;
  if (page_size > kMaxPageSize) page_size = kMaxPageSize;
  StatusOr<int64_t> after = ParsePageToken(page_token);
  if (!after.ok()) return after.status();
  StatusOr<std::vector<core::SessionSummary>> rows =
      WithReader([&](Db* db) { return ReadSummariesAfter(db, *after, page_size + 1); });
  if (!rows.ok()) return rows.status();
  core::SessionPage page;
  page.sessions = std::move(rows).value();
  if (static_cast<int>(page.sessions.size()) > page_size) {
    page.sessions.resize(page_size);
    page.next_page_token = std::to_string(page.sessions.back().upload_seq);
  }
  return page;
}

Status SqliteStoreImpl::DeleteSession(const std::string& id) {
  {
    std::lock_guard<std::mutex> lock(write_mutex_);
    Transaction txn(&writer_);
    EXOMAP_RETURN_IF_ERROR(txn.status());
    StatusOr<core::SessionSummary> summary = ReadSummary(&writer_, id);
    if (!summary.ok()) return summary.status();
    if (summary->state == core::SessionState::kMerging) {
      return core::FailedPrecondition("session " + id +
                                      " is being merged; delete it after the merge has ended "
                                      "(exomap upload --wait or WatchSession shows when)");
    }
    EXOMAP_RETURN_IF_ERROR(CheckSessionNotOnHeadLine(&writer_, id));
    StatusOr<int64_t> abandoned = DeleteVersionsHolding(&writer_, id);
    if (!abandoned.ok()) return abandoned.status();
    StatusOr<Stmt> stmt = writer_.Prepare("DELETE FROM sessions WHERE id = ?");
    if (!stmt.ok()) return stmt.status();
    stmt->Bind(1, id);
    EXOMAP_RETURN_IF_ERROR(stmt->Run());
    if (writer_.Changes() == 0) return core::NotFound("no session with id '" + id + "'");
    EXOMAP_RETURN_IF_ERROR(txn.Commit());
  }
  cache_.ErasePrefix(SessionKeyPrefix(id));
  return Status::Ok();
}

Status SqliteStoreImpl::SetSessionState(const std::string& id, core::SessionState state,
                                        const std::string& reason) {
  std::lock_guard<std::mutex> lock(write_mutex_);
  StatusOr<Stmt> stmt = writer_.Prepare(
      "UPDATE sessions SET state = ?1, reason = ?2, retry_may_help = 0, interrupted_merges = "
      "CASE WHEN ?1 = 'merging' THEN interrupted_merges ELSE 0 END WHERE id = ?3");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, std::string_view(core::SessionStateName(state))).Bind(2, reason).Bind(3, id);
  EXOMAP_RETURN_IF_ERROR(stmt->Run());
  if (writer_.Changes() == 0) return core::NotFound("no session with id '" + id + "'");
  return Status::Ok();
}

Status SqliteStoreImpl::RecordRejection(const std::string& id, const std::string& reason,
                                        bool retry_may_help) {
  std::lock_guard<std::mutex> lock(write_mutex_);
  StatusOr<Stmt> stmt = writer_.Prepare(
      "UPDATE sessions SET state = 'rejected', reason = ?, retry_may_help = ?, "
      "interrupted_merges = 0 WHERE id = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, reason).Bind(2, int64_t{retry_may_help ? 1 : 0}).Bind(3, id);
  EXOMAP_RETURN_IF_ERROR(stmt->Run());
  if (writer_.Changes() == 0) return core::NotFound("no session with id '" + id + "'");
  return Status::Ok();
}

Status SqliteStoreImpl::StartAutomaticRetry(const std::string& id, const std::string& reason) {
  std::lock_guard<std::mutex> lock(write_mutex_);
  StatusOr<Stmt> stmt = writer_.Prepare(
      "UPDATE sessions SET state = 'received', reason = ?, retry_may_help = 0, "
      "automatic_retries = automatic_retries + 1 WHERE id = ? AND state = 'rejected' AND "
      "retry_may_help = 1");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, reason).Bind(2, id);
  EXOMAP_RETURN_IF_ERROR(stmt->Run());
  if (writer_.Changes() == 0) {
    return core::FailedPrecondition("session '" + id +
                                    "' is no longer a rejected session that a retry may help");
  }
  return Status::Ok();
}

StatusOr<std::vector<InterruptedMerge>> SqliteStoreImpl::RecoverInterruptedMerges(
    int64_t max_interruptions) {
  std::lock_guard<std::mutex> lock(write_mutex_);
  Transaction txn(&writer_);
  EXOMAP_RETURN_IF_ERROR(txn.status());
  StatusOr<Stmt> found = writer_.Prepare(
      "UPDATE sessions SET interrupted_merges = interrupted_merges + 1 WHERE state = 'merging' "
      "RETURNING id, name, interrupted_merges");
  if (!found.ok()) return found.status();
  std::vector<InterruptedMerge> sessions;
  EXOMAP_RETURN_IF_ERROR(found->ForEachRow([&](const Stmt& row) {
    InterruptedMerge s{row.Text(0), row.Text(1), row.Int(2)};
    s.rejected = s.interruptions >= max_interruptions;
    sessions.push_back(std::move(s));
    return Status::Ok();
  }));
  StatusOr<Stmt> update = writer_.Prepare("UPDATE sessions SET state = ?, reason = ? WHERE id = ?");
  if (!update.ok()) return update.status();
  for (const InterruptedMerge& s : sessions) {
    const std::string reason =
        s.rejected ? "its merge was cut off " + std::to_string(s.interruptions) +
                         " times in a row (exomapd crashed or was killed during it) and is not "
                         "tried again; RemergeSession tries once more"
                   : "";
    update->Reset();
    update->Bind(1, std::string_view(s.rejected ? "rejected" : "received"))
        .Bind(2, reason)
        .Bind(3, s.id);
    EXOMAP_RETURN_IF_ERROR(update->Run());
  }
  EXOMAP_RETURN_IF_ERROR(txn.Commit());
  return sessions;
}

StatusOr<std::shared_ptr<const std::string>> SqliteStoreImpl::GetBlob(const std::string& session_id,
                                                                      int64_t vertex_id,
                                                                      BlobKind kind) {
  const std::string key = BlobKey(session_id, vertex_id, kind);
  if (BlobCache::Value hit = cache_.Get(key)) {
    cache_hits_.fetch_add(1, std::memory_order_relaxed);
    return hit;
  }
  const uint64_t generation = cache_.Generation();  // before the read: see BlobCache::Insert
  StatusOr<std::string> bytes =
      WithReader([&](Db* db) { return ReadBlob(db, session_id, vertex_id, kind); });
  if (!bytes.ok()) return bytes.status();
  blob_reads_.fetch_add(1, std::memory_order_relaxed);
  auto value = std::make_shared<const std::string>(std::move(bytes).value());
  cache_.Insert(key, value, generation);
  return std::shared_ptr<const std::string>(std::move(value));
}

Status SqliteStoreImpl::PutBlob(const std::string& session_id, int64_t vertex_id, BlobKind kind,
                                const std::string& bytes) {
  if (kind == BlobKind::kCloud && bytes.size() % 12 != 0) {
    return core::InvalidArgument("a cloud blob holds float32 x, y, z (12 bytes a point); got " +
                                 std::to_string(bytes.size()) + " bytes");
  }
  StatusOr<EncodedBlob> blob = EncodeBlob(vertex_id, kind, bytes);
  if (!blob.ok()) return blob.status();
  {
    std::lock_guard<std::mutex> lock(write_mutex_);
    Transaction txn(&writer_);
    EXOMAP_RETURN_IF_ERROR(txn.status());
    StatusOr<bool> exists = VertexExists(&writer_, session_id, vertex_id);
    if (!exists.ok()) return exists.status();
    if (!*exists) {
      return core::NotFound("session '" + session_id + "' has no vertex " +
                            std::to_string(vertex_id));
    }
    StatusOr<int64_t> delta = UpsertBlob(&writer_, session_id, *blob);
    if (!delta.ok()) return delta.status();
    EXOMAP_RETURN_IF_ERROR(AddBlobBytes(&writer_, session_id, *delta));
    EXOMAP_RETURN_IF_ERROR(txn.Commit());
  }
  cache_.Erase(BlobKey(session_id, vertex_id, kind));
  return Status::Ok();
}

StatusOr<core::MapState> SqliteStoreImpl::LoadHead() {
  return WithReader([&](Db* db) -> StatusOr<core::MapState> {
    Transaction snapshot(db, "BEGIN");  // head and its rows from one snapshot
    if (!snapshot.status().ok()) return snapshot.status();
    StatusOr<int64_t> head = ReadMapHead(db);
    if (!head.ok()) return head.status();
    if (*head == 0) return core::MapState{};
    return ReadMapVersion(db, *head);
  });
}

Status SqliteStoreImpl::CommitVersion(const core::MapState& state,
                                      const std::string& merged_session,
                                      core::SessionState merged_session_state,
                                      const std::string& reason,
                                      const std::map<std::string, std::string>& blobs) {
  EXOMAP_RETURN_IF_ERROR(ValidateMapState(state, merged_session));
  StatusOr<std::vector<EncodedVersionBlob>> encoded = EncodeVersionBlobs(blobs);  // unlocked
  if (!encoded.ok()) return encoded.status();
  const VersionCommit commit{merged_session, merged_session_state, reason, NowMs()};
  std::lock_guard<std::mutex> lock(write_mutex_);
  Transaction txn(&writer_);
  EXOMAP_RETURN_IF_ERROR(txn.status());
  EXOMAP_RETURN_IF_ERROR(WriteMapVersion(&writer_, state, commit));
  EXOMAP_RETURN_IF_ERROR(InsertVersionBlobs(&writer_, state.version, *encoded));
  return txn.Commit();
}

StatusOr<core::RollbackResult> SqliteStoreImpl::Rollback(int64_t to_version) {
  std::lock_guard<std::mutex> lock(write_mutex_);
  Transaction txn(&writer_);
  EXOMAP_RETURN_IF_ERROR(txn.status());
  StatusOr<core::RollbackResult> result = RollbackRows(&writer_, to_version);
  if (!result.ok()) return result.status();
  EXOMAP_RETURN_IF_ERROR(txn.Commit());
  return result;
}

Status SqliteStoreImpl::ReplaceVocabulary(const std::string& name, const std::string& vocabulary,
                                          const std::vector<core::KeyframeBowBlob>& bows) {
  std::vector<EncodedBlob> encoded;  // views bows' bytes, which outlive it
  encoded.reserve(bows.size());
  for (const core::KeyframeBowBlob& bow : bows) {
    StatusOr<EncodedBlob> blob = EncodeBlob(bow.vertex_id, BlobKind::kBowVector, bow.bytes);
    if (!blob.ok()) return blob.status();
    encoded.push_back(std::move(blob).value());
  }
  {
    std::lock_guard<std::mutex> lock(write_mutex_);
    Transaction txn(&writer_);
    EXOMAP_RETURN_IF_ERROR(txn.status());
    EXOMAP_RETURN_IF_ERROR(UpsertMapBlob(&writer_, name, vocabulary));
    std::map<std::string, int64_t> byte_deltas;
    for (size_t i = 0; i < bows.size(); ++i) {
      StatusOr<bool> exists = VertexExists(&writer_, bows[i].session_id, bows[i].vertex_id);
      if (!exists.ok()) return exists.status();
      if (!*exists) {
        return core::NotFound("session '" + bows[i].session_id + "' has no vertex " +
                              std::to_string(bows[i].vertex_id));
      }
      StatusOr<int64_t> delta = UpsertBlob(&writer_, bows[i].session_id, encoded[i]);
      if (!delta.ok()) return delta.status();
      byte_deltas[bows[i].session_id] += *delta;
    }
    for (const auto& [session, delta] : byte_deltas) {
      EXOMAP_RETURN_IF_ERROR(AddBlobBytes(&writer_, session, delta));
    }
    EXOMAP_RETURN_IF_ERROR(txn.Commit());
  }
  for (const core::KeyframeBowBlob& bow : bows) {
    cache_.Erase(BlobKey(bow.session_id, bow.vertex_id, BlobKind::kBowVector));
  }
  return Status::Ok();
}

StoreStats SqliteStoreImpl::stats() const {
  StoreStats s;
  s.blob_reads = blob_reads_.load(std::memory_order_relaxed);
  s.cache_hits = cache_hits_.load(std::memory_order_relaxed);
  s.cache_bytes = cache_.bytes();
  auto pages = [](const Db& db) {
    int current = 0, high = 0;
    sqlite3_db_status(db.handle(), SQLITE_DBSTATUS_CACHE_MISS, &current, &high, 0);
    return int64_t{current};
  };
  s.db_pages_read = pages(writer_);
  for (const auto& db : pool_.all()) s.db_pages_read += pages(*db);
  return s;
}

}  // namespace

StatusOr<std::unique_ptr<SqliteStore>> SqliteStore::Open(const std::filesystem::path& path,
                                                         const StoreOptions& options) {
  const std::string name = path.string();
  const bool in_memory = name.empty() || name == ":memory:";
  if (options.blob_cache_bytes < 0) return core::InvalidArgument("blob_cache_bytes < 0");
  if (!in_memory && options.read_connections < 1) {
    return core::InvalidArgument("read_connections must be at least 1");
  }
  StatusOr<Db> writer = Db::Open(in_memory ? ":memory:" : name,
                                 SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                                 options.busy_timeout_ms);
  if (!writer.ok()) return writer.status();
  EXOMAP_RETURN_IF_ERROR(Configure(&*writer, /*writer=*/true, in_memory));
  EXOMAP_RETURN_IF_ERROR(MigrateTo(&*writer, kLatestSchemaVersion));
  StatusOr<int> version = SchemaVersion(&*writer);
  if (!version.ok()) return version.status();
  auto store = std::make_unique<SqliteStoreImpl>(std::move(writer).value(), *version, options);
  for (int i = 0; !in_memory && i < options.read_connections; ++i) {
    StatusOr<Db> reader =
        Db::Open(name, SQLITE_OPEN_READONLY | SQLITE_OPEN_FULLMUTEX, options.busy_timeout_ms);
    if (!reader.ok()) return reader.status();
    EXOMAP_RETURN_IF_ERROR(Configure(&*reader, /*writer=*/false, in_memory));
    store->pool()->Add(std::move(reader).value());
  }
  return std::unique_ptr<SqliteStore>(std::move(store));
}

}  // namespace exomap::storage
