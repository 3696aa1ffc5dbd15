#include "storage/blob_rows.h"

#include "storage/blob_codec.h"

namespace exomap::storage {
namespace {

using core::BlobKind;
using core::Status;
using core::StatusOr;

std::string Describe(const std::string& session_id, int64_t vertex_id, BlobKind kind) {
  return std::string("the '") + core::BlobKindName(kind) + "' blob of vertex " +
         std::to_string(vertex_id) + " in session " + session_id;
}

Status WithContext(const Status& status, const std::string& context) {
  return Status(status.code(), context + ": " + status.message());
}

void BindBlob(Stmt* stmt, const std::string& session_id, const EncodedBlob& blob) {
  stmt->Bind(1, session_id)
      .Bind(2, blob.vertex_id)
      .Bind(3, std::string_view(core::BlobKindName(blob.kind)))
      .Bind(4, std::string_view(blob.codec))
      .Bind(5, blob.size)
      .Bind(6, static_cast<int64_t>(blob.stored().size()))
      .Bind(7, blob.checksum)
      .BindBlob(8, blob.stored());
}

constexpr const char* kInsertSql =
    "INSERT INTO blobs (session_id, vertex_id, kind, codec, size, stored_size, checksum, data) "
    "VALUES (?, ?, ?, ?, ?, ?, ?, ?)";

}  // namespace

StatusOr<EncodedBlob> EncodeBlob(int64_t vertex_id, BlobKind kind, std::string_view bytes) {
  EncodedBlob blob;
  blob.vertex_id = vertex_id;
  blob.kind = kind;
  blob.size = static_cast<int64_t>(bytes.size());
  blob.checksum = Sha256Hex(bytes);
  if (blob.checksum.empty()) return core::ResourceExhausted("SHA-256 failed (out of memory?)");
  if (kind == BlobKind::kCloud) {
    StatusOr<std::string> compressed = ZlibCompress(bytes);
    if (!compressed.ok()) return compressed.status();
    blob.codec = "zlib";
    blob.compressed = true;
    blob.owned = std::move(compressed).value();
  } else {
    blob.external = bytes;
  }
  return blob;
}

Status InsertBlob(Db* db, const std::string& session_id, const EncodedBlob& blob) {
  StatusOr<Stmt> stmt = db->Prepare(kInsertSql);
  if (!stmt.ok()) return stmt.status();
  BindBlob(&*stmt, session_id, blob);
  Status status = stmt->Run();
  if (!status.ok()) {
    return WithContext(status, "storing " + Describe(session_id, blob.vertex_id, blob.kind) +
                                   " (is the vertex in the session, and the keyframe unique?)");
  }
  return Status::Ok();
}

StatusOr<int64_t> UpsertBlob(Db* db, const std::string& session_id, const EncodedBlob& blob) {
  StatusOr<Stmt> old = db->Prepare(
      "SELECT stored_size FROM blobs WHERE session_id = ? AND vertex_id = ? AND kind = ?");
  if (!old.ok()) return old.status();
  old->Bind(1, session_id).Bind(2, blob.vertex_id).Bind(3, core::BlobKindName(blob.kind));
  StatusOr<bool> row = old->Step();
  if (!row.ok()) return row.status();
  const int64_t old_size = *row ? old->Int(0) : 0;
  StatusOr<Stmt> stmt = db->Prepare(
      std::string(kInsertSql) +
      " ON CONFLICT (session_id, vertex_id, kind) DO UPDATE SET codec = excluded.codec, "
      "size = excluded.size, stored_size = excluded.stored_size, "
      "checksum = excluded.checksum, data = excluded.data");
  if (!stmt.ok()) return stmt.status();
  BindBlob(&*stmt, session_id, blob);
  Status status = stmt->Run();
  if (!status.ok()) {
    return WithContext(status, "storing " + Describe(session_id, blob.vertex_id, blob.kind));
  }
  return static_cast<int64_t>(blob.stored().size()) - old_size;
}

StatusOr<std::string> ReadBlob(Db* db, const std::string& session_id, int64_t vertex_id,
                               BlobKind kind) {
  StatusOr<Stmt> stmt = db->Prepare(
      "SELECT codec, size, checksum, data FROM blobs "
      "WHERE session_id = ? AND vertex_id = ? AND kind = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, session_id).Bind(2, vertex_id).Bind(3, core::BlobKindName(kind));
  StatusOr<bool> row = stmt->Step();
  if (!row.ok()) return row.status();
  if (!*row) return core::NotFound("there is no " + Describe(session_id, vertex_id, kind));
  const std::string codec = stmt->Text(0);
  const int64_t size = stmt->Int(1);
  const std::string checksum = stmt->Text(2);
  return DecodeStoredBlob(Describe(session_id, vertex_id, kind), codec, size, checksum, stmt->Blob(3));
}

}  // namespace exomap::storage
