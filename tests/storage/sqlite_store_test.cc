// What a user of the store would notice: lost or altered sessions, partial uploads, stale or
// corrupt blobs returned as good, pages that skip sessions.

#include "storage/sqlite_store.h"

#include <gtest/gtest.h>

#include "core/store/cloud_blob.h"
#include "storage/blob_codec.h"
#include "storage/migrations.h"
#include "storage/prepared_keyframe.h"
#include "storage/session_digest.h"
#include "tests/storage/store_test_util.h"

namespace exomap::storage {
namespace {

using core::BlobKind;
using core::StatusCode;
using testing::MakeSession;
using testing::RawQueryInt;
using testing::RawQueryText;
using testing::SessionId;
using testing::TempDir;

std::unique_ptr<SqliteStore> OpenOrDie(const std::filesystem::path& path,
                                       const StoreOptions& options = {}) {
  auto store = SqliteStore::Open(path, options);
  EXPECT_TRUE(store.ok()) << store.status().ToString();
  return store.ok() ? std::move(store).value() : nullptr;
}

core::SessionSummary PutOrDie(SqliteStore* store, const core::Session& s) {
  auto put = store->PutSession(s, SessionDigest(s));
  EXPECT_TRUE(put.ok()) << put.status().ToString();
  return put.ok() ? put->summary : core::SessionSummary{};
}

std::string BlobOrEmpty(SqliteStore* store, const std::string& id, int64_t v, BlobKind kind) {
  auto blob = store->GetBlob(id, v, kind);
  EXPECT_TRUE(blob.ok()) << blob.status().ToString();
  return blob.ok() ? **blob : std::string();
}

int64_t RowsOf(const std::filesystem::path& db, const std::string& table, const std::string& id) {
  return RawQueryInt(db, "SELECT count(*) FROM " + table + " WHERE " +
                             (table == "sessions" ? "id" : "session_id") + " = '" + id + "'");
}

TEST(SqliteStoreTest, RoundTripKeepsHeaderAndEveryBlobByteForByte) {
  TempDir dir;
  auto store = OpenOrDie(dir.File("store.db"));
  ASSERT_NE(store, nullptr);
  const core::Session s = MakeSession(SessionId(1), 5, 3000, 400, 1);
  const core::SessionSummary summary = PutOrDie(store.get(), s);
  EXPECT_EQ(summary.id, s.header.id);
  EXPECT_EQ(summary.upload_seq, 1);
  EXPECT_EQ(summary.vertex_count, 5);
  EXPECT_EQ(summary.edge_count, 4);
  EXPECT_EQ(summary.keyframe_count, 5);
  EXPECT_EQ(summary.state, core::SessionState::kReceived);
  EXPECT_EQ(summary.content_digest, SessionDigest(s));
  EXPECT_EQ(summary.blob_bytes,
            RawQueryInt(dir.File("store.db"), "SELECT sum(length(data)) FROM blobs"));

  auto header = store->GetSessionHeader(s.header.id);
  ASSERT_TRUE(header.ok()) << header.status().ToString();
  EXPECT_EQ(*header, s.header);
  for (const core::Keyframe& k : s.keyframes) {
    EXPECT_EQ(BlobOrEmpty(store.get(), s.header.id, k.vertex_id, BlobKind::kColor), k.color_png);
    EXPECT_EQ(BlobOrEmpty(store.get(), s.header.id, k.vertex_id, BlobKind::kDepth), k.depth_png);
    auto cloud =
        core::DecodeCloudBlob(BlobOrEmpty(store.get(), s.header.id, k.vertex_id, BlobKind::kCloud));
    ASSERT_TRUE(cloud.ok());
    EXPECT_EQ(*cloud, k.cloud);
    auto right = store->GetBlob(s.header.id, k.vertex_id, BlobKind::kRight);
    if (k.right_png.empty()) {
      EXPECT_EQ(right.status().code(), StatusCode::kNotFound);
    } else {
      ASSERT_TRUE(right.ok());
      EXPECT_EQ(**right, k.right_png);
    }
  }
  EXPECT_EQ(store->GetSessionHeader("no-such-id").status().code(), StatusCode::kNotFound);
}

// The keyframes of `s` one at a time, prepared as PutSessionFrom reads them; `fail_at` >= 0
// makes that keyframe an error instead.
SqliteStore::PreparedSource KeyframesOf(const core::Session& s, size_t* next, int fail_at = -1) {
  return [&s, next, fail_at]() -> core::StatusOr<std::optional<std::string>> {
    if (static_cast<int>(*next) == fail_at) return core::Internal("the spool broke");
    if (*next == s.keyframes.size()) return std::optional<std::string>();
    core::StatusOr<std::string> prepared = PrepareKeyframe(s.keyframes[(*next)++]);
    if (!prepared.ok()) return prepared.status();
    return std::optional<std::string>(std::move(prepared).value());
  };
}

TEST(SqliteStoreTest, ASessionPutAKeyframeAtATimeIsStoredAsAWholeOne) {
  TempDir dir;
  auto whole = OpenOrDie(dir.File("whole.db"));
  auto streamed = OpenOrDie(dir.File("streamed.db"));
  ASSERT_NE(whole, nullptr);
  ASSERT_NE(streamed, nullptr);
  const core::Session s = MakeSession(SessionId(1), 5, 3000, 400, 1);
  const core::SessionSummary expected = PutOrDie(whole.get(), s);
  size_t next = 0;
  auto put = streamed->PutSessionFrom(s.header, 5, SessionDigest(s), KeyframesOf(s, &next));
  ASSERT_TRUE(put.ok()) << put.status().ToString();
  EXPECT_FALSE(put->already_stored);
  EXPECT_EQ(put->summary.keyframe_count, 5);
  EXPECT_EQ(put->summary.blob_bytes, expected.blob_bytes);
  EXPECT_EQ(put->summary.content_digest, expected.content_digest);
  EXPECT_EQ(streamed->GetSessionSummary(s.header.id)->blob_bytes, expected.blob_bytes);
  for (const core::Keyframe& k : s.keyframes) {
    for (BlobKind kind : {BlobKind::kColor, BlobKind::kDepth, BlobKind::kCloud}) {
      EXPECT_EQ(BlobOrEmpty(streamed.get(), s.header.id, k.vertex_id, kind),
                BlobOrEmpty(whole.get(), s.header.id, k.vertex_id, kind));
    }
    EXPECT_EQ(streamed->GetBlob(s.header.id, k.vertex_id, BlobKind::kRight).ok(),
              !k.right_png.empty());
  }
  // Retried: the stored summary, the keyframes not read again.
  size_t retried = 0;
  auto again = streamed->PutSessionFrom(s.header, 5, SessionDigest(s), KeyframesOf(s, &retried));
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_TRUE(again->already_stored);
  EXPECT_EQ(retried, 0u);
}

TEST(SqliteStoreTest, ASessionPutAKeyframeAtATimeStoresNothingWhenAKeyframeFails) {
  TempDir dir;
  auto store = OpenOrDie(dir.File("store.db"));
  ASSERT_NE(store, nullptr);
  const core::Session s = MakeSession(SessionId(1), 4, 500, 20, 1);
  size_t next = 0;
  auto failed = store->PutSessionFrom(s.header, 4, SessionDigest(s), KeyframesOf(s, &next, 2));
  EXPECT_EQ(failed.status().code(), StatusCode::kInternal);
  EXPECT_EQ(store->GetSessionSummary(s.header.id).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(RowsOf(dir.File("store.db"), "blobs", s.header.id), 0);
  next = 0;
  auto short_count = store->PutSessionFrom(s.header, 5, SessionDigest(s), KeyframesOf(s, &next));
  EXPECT_FALSE(short_count.ok());
  EXPECT_EQ(store->GetSessionSummary(s.header.id).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(PutOrDie(store.get(), s).upload_seq, 1);
}

TEST(SqliteStoreTest, ADamagedPreparedKeyframeStoresNothing) {
  TempDir dir;
  auto store = OpenOrDie(dir.File("store.db"));
  ASSERT_NE(store, nullptr);
  const core::Session s = MakeSession(SessionId(1), 1, 500, 20, 1);
  auto prepared = PrepareKeyframe(s.keyframes[0]);
  ASSERT_TRUE(prepared.ok());
  std::string cut = prepared->substr(0, prepared->size() - 3);
  bool given = false;
  auto put = store->PutSessionFrom(s.header, 1, SessionDigest(s),
                                   [&]() -> core::StatusOr<std::optional<std::string>> {
                                     if (given) return std::optional<std::string>();
                                     given = true;
                                     return std::optional<std::string>(cut);
                                   });
  EXPECT_EQ(put.status().code(), StatusCode::kDataLoss);
  EXPECT_EQ(store->GetSessionSummary(s.header.id).status().code(), StatusCode::kNotFound);
}

TEST(SqliteStoreTest, CloudsAreStoredCompressed) {
  TempDir dir;
  auto store = OpenOrDie(dir.File("store.db"));
  ASSERT_NE(store, nullptr);
  core::Session s = MakeSession(SessionId(1), 1, 10, 5000, 2);
  for (Eigen::Vector3f& p : s.keyframes[0].cloud) p.z() = 0.5f;  // a flat, compressible floor
  PutOrDie(store.get(), s);
  EXPECT_EQ(RawQueryText(dir.File("store.db"), "SELECT codec FROM blobs WHERE kind = 'cloud'"),
            "zlib");
  EXPECT_LT(RawQueryInt(dir.File("store.db"), "SELECT length(data) FROM blobs WHERE kind='cloud'"),
            5000 * 12);
  EXPECT_EQ(RawQueryInt(dir.File("store.db"), "SELECT size FROM blobs WHERE kind = 'cloud'"),
            5000 * 12);
}

TEST(SqliteStoreTest, RetriedUploadIsIdempotentAndChangedContentIsRefused) {
  TempDir dir;
  auto store = OpenOrDie(dir.File("store.db"));
  ASSERT_NE(store, nullptr);
  const core::Session s = MakeSession(SessionId(1), 3, 100, 10, 1);
  const core::SessionSummary first = PutOrDie(store.get(), s);
  auto again = store->PutSession(s, SessionDigest(s));
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_TRUE(again->already_stored);
  EXPECT_EQ(again->summary.upload_seq, first.upload_seq);
  EXPECT_EQ(RawQueryInt(dir.File("store.db"), "SELECT count(*) FROM sessions"), 1);

  core::Session changed = s;
  changed.header.vertices[0].label = "stairs";
  auto refused = store->PutSession(changed, SessionDigest(changed));
  EXPECT_EQ(refused.status().code(), StatusCode::kAlreadyExists);
  EXPECT_NE(refused.status().message().find(s.header.id), std::string::npos);
  auto header = store->GetSessionHeader(s.header.id);
  ASSERT_TRUE(header.ok());
  EXPECT_EQ(header->vertices[0].label, s.header.vertices[0].label);
}

// A failure half-way through an upload leaves no trace: no session, vertex, edge or blob,
// and the upload sequence does not skip a number. Also shows foreign keys are enforced.
TEST(SqliteStoreTest, FailedUploadStoresNothing) {
  TempDir dir;
  const auto db = dir.File("store.db");
  auto store = OpenOrDie(db);
  ASSERT_NE(store, nullptr);
  core::Session unknown_vertex = MakeSession(SessionId(1), 4, 500, 20, 1);
  unknown_vertex.keyframes.back().vertex_id = 999999;  // no such vertex: the last insert fails
  core::Session duplicate = MakeSession(SessionId(2), 4, 500, 20, 2);
  duplicate.keyframes.push_back(duplicate.keyframes.front());
  for (const core::Session* bad : {&unknown_vertex, &duplicate}) {
    auto put = store->PutSession(*bad, SessionDigest(*bad));
    EXPECT_FALSE(put.ok());
    EXPECT_EQ(put.status().code(), StatusCode::kInvalidArgument) << put.status().ToString();
    for (const char* table : {"sessions", "vertices", "edges", "blobs"}) {
      EXPECT_EQ(RowsOf(db, table, bad->header.id), 0) << table;
    }
    EXPECT_EQ(store->GetSessionSummary(bad->header.id).status().code(), StatusCode::kNotFound);
  }
  EXPECT_EQ(PutOrDie(store.get(), MakeSession(SessionId(3), 2, 10, 1, 3)).upload_seq, 1);
}

TEST(SqliteStoreTest, SessionsSurviveCloseAndReopen) {
  TempDir dir;
  std::vector<core::Session> sessions;
  {
    auto store = OpenOrDie(dir.File("store.db"));
    ASSERT_NE(store, nullptr);
    for (int i = 0; i < 3; ++i) {
      sessions.push_back(MakeSession(SessionId(i), 3, 700, 50, 10 + i));
      PutOrDie(store.get(), sessions.back());
    }
    ASSERT_TRUE(store
                    ->SetSessionState(sessions[1].header.id, core::SessionState::kRejected,
                                      "too few matches")
                    .ok());
  }
  auto store = OpenOrDie(dir.File("store.db"));
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->schema_version(), kLatestSchemaVersion);
  auto page = store->ListSessions(10, "");
  ASSERT_TRUE(page.ok());
  ASSERT_EQ(page->sessions.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(page->sessions[i].id, sessions[i].header.id);
    auto header = store->GetSessionHeader(sessions[i].header.id);
    ASSERT_TRUE(header.ok());
    EXPECT_EQ(*header, sessions[i].header);
    const core::Keyframe& k = sessions[i].keyframes[2];
    EXPECT_EQ(BlobOrEmpty(store.get(), sessions[i].header.id, k.vertex_id, BlobKind::kColor),
              k.color_png);
  }
  EXPECT_EQ(page->sessions[1].state, core::SessionState::kRejected);
  EXPECT_EQ(page->sessions[1].reason, "too few matches");
  // The next upload continues the sequence.
  EXPECT_EQ(PutOrDie(store.get(), MakeSession(SessionId(9), 1, 1, 1, 9)).upload_seq, 4);
}

// Startup, listing and headers read no blob: pages read stay a small fraction of the file.
TEST(SqliteStoreTest, ListingAndHeadersReadNoBlob) {
  TempDir dir;
  const auto db = dir.File("store.db");
  {
    auto store = OpenOrDie(db);
    ASSERT_NE(store, nullptr);
    for (int i = 0; i < 30; ++i) PutOrDie(store.get(), MakeSession(SessionId(i), 4, 20000, 500, i));
  }
  const int64_t pages_in_file = RawQueryInt(db, "PRAGMA page_count");
  auto store = OpenOrDie(db);
  ASSERT_NE(store, nullptr);
  auto page = store->ListSessions(0, "");
  ASSERT_TRUE(page.ok());
  ASSERT_EQ(page->sessions.size(), 30u);
  for (const core::SessionSummary& s : page->sessions) {
    ASSERT_TRUE(store->GetSessionHeader(s.id).ok());
    ASSERT_TRUE(store->GetSessionSummary(s.id).ok());
    EXPECT_GT(s.blob_bytes, 4 * 20000);
  }
  const StoreStats lazy = store->stats();
  EXPECT_EQ(lazy.blob_reads, 0);
  EXPECT_LT(lazy.db_pages_read, pages_in_file / 20)
      << "listing read " << lazy.db_pages_read << " of " << pages_in_file << " pages";
  // Control: one blob read costs at least its own pages, so the counter does see blob reads.
  ASSERT_TRUE(store->GetBlob(SessionId(7), 100, BlobKind::kColor).ok());
  EXPECT_EQ(store->stats().blob_reads, 1);
  EXPECT_GE(store->stats().db_pages_read - lazy.db_pages_read, 20000 / 4096);
}

TEST(SqliteStoreTest, CacheServesRepeatsAndStaysWithinItsBound) {
  TempDir dir;
  StoreOptions options;
  options.blob_cache_bytes = 100000;
  auto store = OpenOrDie(dir.File("store.db"), options);
  ASSERT_NE(store, nullptr);
  const core::Session s = MakeSession(SessionId(1), 12, 30000, 10, 1);
  PutOrDie(store.get(), s);
  auto first = store->GetBlob(s.header.id, s.keyframes[0].vertex_id, BlobKind::kColor);
  ASSERT_TRUE(first.ok());
  int64_t bytes_read = 0;
  for (const core::Keyframe& k : s.keyframes) {
    const StoreStats before = store->stats();
    auto a = store->GetBlob(s.header.id, k.vertex_id, BlobKind::kColor);
    auto b = store->GetBlob(s.header.id, k.vertex_id, BlobKind::kColor);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a->get(), b->get()) << "the repeat should be the cached object";
    const StoreStats after = store->stats();
    EXPECT_LE(after.blob_reads - before.blob_reads, 1);
    EXPECT_GE(after.cache_hits - before.cache_hits, 1);
    EXPECT_LE(after.cache_bytes, options.blob_cache_bytes);
    bytes_read += static_cast<int64_t>((*a)->size());
  }
  EXPECT_GT(bytes_read, 3 * options.blob_cache_bytes);
  EXPECT_EQ(**first, s.keyframes[0].color_png) << "an evicted blob stays valid for its holder";
  const int64_t reads = store->stats().blob_reads;
  ASSERT_TRUE(store->GetBlob(s.header.id, s.keyframes[0].vertex_id, BlobKind::kColor).ok());
  EXPECT_EQ(store->stats().blob_reads, reads + 1) << "the least recently used blob was evicted";
}

// exomapd empties the cache whenever its merge queue runs empty: the memory goes, the bytes
// a reader holds stay valid, and the next read comes from the file and is cached again.
TEST(SqliteStoreTest, DroppingTheCacheFreesItAndLaterReadsRefillIt) {
  TempDir dir;
  auto store = OpenOrDie(dir.File("store.db"));
  ASSERT_NE(store, nullptr);
  const core::Session s = MakeSession(SessionId(2), 3, 30000, 10, 1);
  PutOrDie(store.get(), s);
  const int64_t v = s.keyframes[0].vertex_id;
  auto held = store->GetBlob(s.header.id, v, BlobKind::kColor);
  ASSERT_TRUE(held.ok());
  ASSERT_GT(store->stats().cache_bytes, 0);
  store->DropBlobCache();
  EXPECT_EQ(store->stats().cache_bytes, 0);
  EXPECT_EQ(**held, s.keyframes[0].color_png);
  const int64_t reads = store->stats().blob_reads;
  auto again = store->GetBlob(s.header.id, v, BlobKind::kColor);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(**again, s.keyframes[0].color_png);
  EXPECT_EQ(store->stats().blob_reads, reads + 1) << "read from the file";
  EXPECT_GT(store->stats().cache_bytes, 0) << "and cached again";
}

// Flips one byte of a stored blob behind the store's back.
void FlipByte(const std::filesystem::path& path, const std::string& kind, int offset) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* read = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT rowid, data FROM blobs WHERE kind = ? LIMIT 1", -1,
                               &read, nullptr),
            SQLITE_OK);
  sqlite3_bind_text(read, 1, kind.c_str(), -1, SQLITE_TRANSIENT);
  ASSERT_EQ(sqlite3_step(read), SQLITE_ROW);
  const int64_t rowid = sqlite3_column_int64(read, 0);
  std::string data(static_cast<const char*>(sqlite3_column_blob(read, 1)),
                   sqlite3_column_bytes(read, 1));
  sqlite3_finalize(read);
  data[offset] = static_cast<char>(data[offset] ^ 0x10);
  sqlite3_stmt* write = nullptr;
  ASSERT_EQ(
      sqlite3_prepare_v2(db, "UPDATE blobs SET data = ? WHERE rowid = ?", -1, &write, nullptr),
      SQLITE_OK);
  sqlite3_bind_blob(write, 1, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
  sqlite3_bind_int64(write, 2, rowid);
  EXPECT_EQ(sqlite3_step(write), SQLITE_DONE);
  sqlite3_finalize(write);
  sqlite3_close(db);
}

TEST(SqliteStoreTest, CorruptBlobIsDataLossNamingWhatIsCorrupt) {
  TempDir dir;
  const auto db = dir.File("store.db");
  auto store = OpenOrDie(db);
  ASSERT_NE(store, nullptr);
  const core::Session s = MakeSession(SessionId(1), 1, 5000, 1000, 1);
  PutOrDie(store.get(), s);
  FlipByte(db, "color", 1234);
  FlipByte(db, "cloud", 100);
  for (BlobKind kind : {BlobKind::kColor, BlobKind::kCloud}) {
    auto blob = store->GetBlob(s.header.id, 100, kind);
    ASSERT_EQ(blob.status().code(), StatusCode::kDataLoss) << blob.status().ToString();
    const std::string& m = blob.status().message();
    EXPECT_NE(m.find(s.header.id), std::string::npos) << m;
    EXPECT_NE(m.find("vertex 100"), std::string::npos) << m;
    EXPECT_NE(m.find(core::BlobKindName(kind)), std::string::npos) << m;
  }
  EXPECT_TRUE(store->GetBlob(s.header.id, 100, BlobKind::kDepth).ok());
}

TEST(SqliteStoreTest, DeleteRemovesEverythingOfOneSessionOnly) {
  TempDir dir;
  const auto db = dir.File("store.db");
  auto store = OpenOrDie(db);
  ASSERT_NE(store, nullptr);
  const core::Session a = MakeSession(SessionId(1), 6, 1000, 30, 1);
  const core::Session b = MakeSession(SessionId(2), 6, 1000, 30, 2);
  PutOrDie(store.get(), a);
  PutOrDie(store.get(), b);
  ASSERT_TRUE(store->GetBlob(a.header.id, 100, BlobKind::kColor).ok());  // now cached
  ASSERT_TRUE(store->DeleteSession(a.header.id).ok());
  EXPECT_EQ(store->GetSessionSummary(a.header.id).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(store->GetBlob(a.header.id, 100, BlobKind::kColor).status().code(),
            StatusCode::kNotFound)
      << "a deleted session's blob must not be served from the cache";
  for (const char* table : {"sessions", "vertices", "edges", "blobs"}) {
    EXPECT_EQ(RowsOf(db, table, a.header.id), 0) << table;
    EXPECT_GT(RowsOf(db, table, b.header.id), 0) << table;
  }
  EXPECT_EQ(RawQueryText(db, "PRAGMA foreign_key_check"), "") << "orphan rows remain";
  EXPECT_EQ(RawQueryText(db, "PRAGMA integrity_check"), "ok");
  auto header = store->GetSessionHeader(b.header.id);
  ASSERT_TRUE(header.ok());
  EXPECT_EQ(*header, b.header);
  EXPECT_EQ(store->DeleteSession(a.header.id).code(), StatusCode::kNotFound);
}

TEST(SqliteStoreTest, PagesCoverAllSessionsInUploadOrder) {
  TempDir dir;
  auto store = OpenOrDie(dir.File("store.db"));
  ASSERT_NE(store, nullptr);
  for (int i = 0; i < 7; ++i) PutOrDie(store.get(), MakeSession(SessionId(i), 1, 10, 1, i));
  std::vector<std::string> ids;
  std::vector<size_t> sizes;
  std::string token;
  int64_t last_seq = 0;
  do {
    auto page = store->ListSessions(3, token);
    ASSERT_TRUE(page.ok()) << page.status().ToString();
    sizes.push_back(page->sessions.size());
    for (const auto& s : page->sessions) {
      EXPECT_GT(s.upload_seq, last_seq);
      last_seq = s.upload_seq;
      ids.push_back(s.id);
    }
    token = page->next_page_token;
    if (sizes.size() == 1) {
      ASSERT_TRUE(store->DeleteSession(SessionId(4)).ok());  // deleted mid-listing
    }
  } while (!token.empty() && sizes.size() < 10);
  EXPECT_EQ(sizes, (std::vector<size_t>{3, 3}));
  EXPECT_EQ(ids, (std::vector<std::string>{SessionId(0), SessionId(1), SessionId(2), SessionId(3),
                                           SessionId(5), SessionId(6)}));
  for (const char* bad : {"abc", "-1", "3x", "0", " 3", "99999999999999999999999"}) {
    EXPECT_EQ(store->ListSessions(3, bad).status().code(), StatusCode::kInvalidArgument) << bad;
  }
  EXPECT_EQ(store->ListSessions(-1, "").status().code(), StatusCode::kInvalidArgument);
}

TEST(SqliteStoreTest, DatabaseIsWalAndConsistent) {
  TempDir dir;
  const auto db = dir.File("store.db");
  auto store = OpenOrDie(db);
  ASSERT_NE(store, nullptr);
  PutOrDie(store.get(), MakeSession(SessionId(1), 3, 100, 10, 1));
  EXPECT_EQ(RawQueryText(db, "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(RawQueryText(db, "PRAGMA integrity_check"), "ok");
  EXPECT_EQ(RawQueryText(db, "PRAGMA foreign_key_check"), "");
}

TEST(SqliteStoreTest, StateChangesAreStoredAndUnknownIdsRefused) {
  auto store = OpenOrDie(":memory:");
  ASSERT_NE(store, nullptr);
  const core::Session s = MakeSession(SessionId(1), 2, 10, 1, 1);
  PutOrDie(store.get(), s);
  ASSERT_TRUE(store->SetSessionState(s.header.id, core::SessionState::kMerged, "").ok());
  auto summary = store->GetSessionSummary(s.header.id);
  ASSERT_TRUE(summary.ok());
  EXPECT_EQ(summary->state, core::SessionState::kMerged);
  EXPECT_EQ(store->SetSessionState("nope", core::SessionState::kMerged, "").code(),
            StatusCode::kNotFound);
}

// The merging check is the delete's own (one transaction), not a caller's earlier read: a
// session whose merge has started is never deleted under it.
TEST(SqliteStoreTest, DeleteRefusesASessionBeingMerged) {
  TempDir dir;
  const auto db = dir.File("store.db");
  auto store = OpenOrDie(db);
  ASSERT_NE(store, nullptr);
  const core::Session s = MakeSession(SessionId(1), 3, 100, 5, 1);
  PutOrDie(store.get(), s);
  ASSERT_TRUE(store->SetSessionState(s.header.id, core::SessionState::kMerging, "").ok());
  core::Status refused = store->DeleteSession(s.header.id);
  EXPECT_EQ(refused.code(), StatusCode::kFailedPrecondition) << refused.ToString();
  EXPECT_NE(refused.message().find("is being merged"), std::string::npos) << refused.message();
  EXPECT_EQ(RowsOf(db, "vertices", s.header.id), 3);
  ASSERT_TRUE(store->SetSessionState(s.header.id, core::SessionState::kRejected, "x").ok());
  EXPECT_TRUE(store->DeleteSession(s.header.id).ok());
}

// Sessions a killed daemon left merging go back to received, counted; at the limit they are
// rejected with a reason; any other state change (a merge that ended) clears the count.
TEST(SqliteStoreTest, InterruptedMergesAreRequeuedThenRejectedAtTheLimit) {
  TempDir dir;
  const auto db = dir.File("store.db");
  auto store = OpenOrDie(db);
  ASSERT_NE(store, nullptr);
  const core::Session a = MakeSession(SessionId(1), 2, 10, 1, 1);
  const core::Session b = MakeSession(SessionId(2), 2, 10, 1, 2);
  PutOrDie(store.get(), a);
  PutOrDie(store.get(), b);
  const std::string& id = a.header.id;
  auto state_of = [&](const std::string& session) {
    return store->GetSessionSummary(session)->state;
  };
  for (int64_t start = 1; start <= 2; ++start) {
    ASSERT_TRUE(store->SetSessionState(id, core::SessionState::kMerging, "").ok());
    auto recovered = store->RecoverInterruptedMerges(3);
    ASSERT_TRUE(recovered.ok()) << recovered.status().ToString();
    ASSERT_EQ(recovered->size(), 1u);
    EXPECT_EQ((*recovered)[0].id, id);
    EXPECT_EQ((*recovered)[0].interruptions, start);
    EXPECT_FALSE((*recovered)[0].rejected);
    EXPECT_EQ(state_of(id), core::SessionState::kReceived);
  }
  EXPECT_EQ(state_of(b.header.id), core::SessionState::kReceived) << "b was never merging";
  ASSERT_TRUE(store->SetSessionState(id, core::SessionState::kMerging, "").ok());
  auto third = store->RecoverInterruptedMerges(3);
  ASSERT_TRUE(third.ok());
  ASSERT_EQ(third->size(), 1u);
  EXPECT_TRUE((*third)[0].rejected);
  auto summary = store->GetSessionSummary(id);
  EXPECT_EQ(summary->state, core::SessionState::kRejected);
  EXPECT_NE(summary->reason.find("cut off 3 times in a row"), std::string::npos)
      << summary->reason;
  EXPECT_TRUE(store->RecoverInterruptedMerges(3)->empty()) << "nothing is merging any more";

  // A remerge (state received) starts the count afresh.
  ASSERT_TRUE(store->SetSessionState(id, core::SessionState::kReceived, "").ok());
  ASSERT_TRUE(store->SetSessionState(id, core::SessionState::kMerging, "").ok());
  auto after_remerge = store->RecoverInterruptedMerges(3);
  ASSERT_EQ(after_remerge->size(), 1u);
  EXPECT_EQ((*after_remerge)[0].interruptions, 1);
  EXPECT_EQ(RawQueryInt(db, "SELECT interrupted_merges FROM sessions WHERE id = '" + id + "'"), 1);
}

TEST(SqliteStoreTest, DerivedBlobsAreStoredReplacedAndCounted) {
  TempDir dir;
  auto store = OpenOrDie(dir.File("store.db"));
  ASSERT_NE(store, nullptr);
  const core::Session s = MakeSession(SessionId(1), 2, 100, 1, 1);
  const int64_t base = PutOrDie(store.get(), s).blob_bytes;
  const std::string orb1 = testing::RandomBytes(3200, 5), orb2 = testing::RandomBytes(640, 6);
  ASSERT_TRUE(store->PutBlob(s.header.id, 103, BlobKind::kOrbFeatures, orb1).ok());
  EXPECT_EQ(BlobOrEmpty(store.get(), s.header.id, 103, BlobKind::kOrbFeatures), orb1);
  ASSERT_TRUE(store->PutBlob(s.header.id, 103, BlobKind::kOrbFeatures, orb2).ok());
  EXPECT_EQ(BlobOrEmpty(store.get(), s.header.id, 103, BlobKind::kOrbFeatures), orb2)
      << "a replaced blob must not be served stale from the cache";
  EXPECT_EQ(store->GetSessionSummary(s.header.id)->blob_bytes, base + 640);
  EXPECT_EQ(store->PutBlob(s.header.id, 7, BlobKind::kBowVector, "x").code(),
            StatusCode::kNotFound);
  EXPECT_EQ(store->PutBlob("nope", 103, BlobKind::kBowVector, "x").code(), StatusCode::kNotFound);
  EXPECT_EQ(store->PutBlob(s.header.id, 103, BlobKind::kCloud, std::string(13, 'x')).code(),
            StatusCode::kInvalidArgument);
}

TEST(SqliteStoreTest, SubmapsAreReplacedKeptAcrossReopenAndDeletedWithTheirSession) {
  TempDir dir;
  const auto db = dir.File("store.db");
  const std::string bytes = testing::RandomBytes(50000, 5) + std::string(200000, 'z');
  {
    auto store = OpenOrDie(db);
    ASSERT_NE(store, nullptr);
    PutOrDie(store.get(), MakeSession(SessionId(1), 3, 100, 10, 1));
    EXPECT_EQ(store->GetSubmap(SessionId(1)).status().code(), core::StatusCode::kNotFound);
    ASSERT_TRUE(store->PutSubmap(SessionId(1), "first").ok());
    ASSERT_TRUE(store->PutSubmap(SessionId(1), bytes).ok()) << "a rebuilt submap replaces it";
    EXPECT_EQ(store->PutSubmap(SessionId(2), bytes).code(), core::StatusCode::kNotFound);
  }
  EXPECT_LT(RawQueryInt(db, "SELECT length(data) FROM session_submaps"), 100000) << "compressed";
  auto store = OpenOrDie(db);
  ASSERT_NE(store, nullptr);
  auto read = store->GetSubmap(SessionId(1));
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_EQ(*read, bytes);
  ASSERT_TRUE(store->DeleteSession(SessionId(1)).ok());
  EXPECT_EQ(RawQueryInt(db, "SELECT count(*) FROM session_submaps"), 0);
}

TEST(SqliteStoreTest, OpenRefusesForeignDatabasesAndBadPaths) {
  TempDir dir;
  const auto foreign = dir.File("other.db");
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(foreign.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE t (x)", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  auto store = SqliteStore::Open(foreign);
  EXPECT_EQ(store.status().code(), StatusCode::kFailedPrecondition) << store.status().ToString();
  auto missing = SqliteStore::Open(dir.File("no/such/dir/store.db"));
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("no/such/dir"), std::string::npos);
}

}  // namespace
}  // namespace exomap::storage
