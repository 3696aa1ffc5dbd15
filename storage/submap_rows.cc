#include "storage/submap_rows.h"

#include "storage/blob_codec.h"

namespace exomap::storage {

using core::Status;
using core::StatusOr;

namespace {

StatusOr<bool> SessionExists(Db* db, const std::string& session_id) {
  StatusOr<Stmt> stmt = db->Prepare("SELECT 1 FROM sessions WHERE id = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, session_id);
  return stmt->Step();
}

}  // namespace

Status UpsertSubmap(Db* db, const std::string& session_id, const std::string& bytes) {
  StatusOr<bool> exists = SessionExists(db, session_id);
  if (!exists.ok()) return exists.status();
  if (!*exists) return core::NotFound("no session '" + session_id + "' to store a submap for");
  StatusOr<std::string> compressed = ZlibCompress(bytes);
  if (!compressed.ok()) return compressed.status();
  const std::string sha256 = Sha256Hex(bytes);
  if (sha256.empty()) return core::ResourceExhausted("SHA-256 failed (out of memory?)");
  StatusOr<Stmt> stmt = db->Prepare(
      "INSERT INTO session_submaps (session_id, codec, size, sha256, data) "
      "VALUES (?, 'zlib', ?, ?, ?) ON CONFLICT (session_id) DO UPDATE SET "
      "codec = excluded.codec, size = excluded.size, sha256 = excluded.sha256, "
      "data = excluded.data");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, session_id).Bind(2, static_cast<int64_t>(bytes.size())).Bind(3, sha256);
  stmt->BindBlob(4, *compressed);
  Status status = stmt->Run();
  if (!status.ok()) {
    return Status(status.code(),
                  "storing the submap of session '" + session_id + "': " + status.message());
  }
  return Status::Ok();
}

StatusOr<std::string> ReadSubmap(Db* db, const std::string& session_id) {
  StatusOr<Stmt> stmt =
      db->Prepare("SELECT codec, size, sha256, data FROM session_submaps WHERE session_id = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, session_id);
  StatusOr<bool> row = stmt->Step();
  if (!row.ok()) return row.status();
  const std::string what = "the submap of session '" + session_id + "'";
  if (!*row) return core::NotFound("there is no " + what);
  return DecodeStoredBlob(what, stmt->Text(0), stmt->Int(1), stmt->Text(2), stmt->Blob(3));
}

}  // namespace exomap::storage
