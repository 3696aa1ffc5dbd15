#include "storage/map_blob_rows.h"

#include "storage/blob_codec.h"

namespace exomap::storage {

using core::Status;
using core::StatusOr;

Status UpsertMapBlob(Db* db, const std::string& name, const std::string& bytes) {
  if (name.empty()) return core::InvalidArgument("a map blob needs a name");
  const std::string checksum = Sha256Hex(bytes);
  if (checksum.empty()) return core::ResourceExhausted("SHA-256 failed (out of memory?)");
  StatusOr<Stmt> stmt = db->Prepare(
      "INSERT INTO map_blobs (name, codec, size, checksum, data) VALUES (?, 'raw', ?, ?, ?) "
      "ON CONFLICT (name) DO UPDATE SET codec = excluded.codec, size = excluded.size, "
      "checksum = excluded.checksum, data = excluded.data");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, name).Bind(2, static_cast<int64_t>(bytes.size())).Bind(3, checksum);
  stmt->BindBlob(4, bytes);
  Status status = stmt->Run();
  if (!status.ok()) {
    return Status(status.code(), "storing map blob '" + name + "': " + status.message());
  }
  return Status::Ok();
}

StatusOr<std::string> ReadMapBlob(Db* db, const std::string& name) {
  StatusOr<Stmt> stmt =
      db->Prepare("SELECT codec, size, checksum, data FROM map_blobs WHERE name = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, name);
  StatusOr<bool> row = stmt->Step();
  if (!row.ok()) return row.status();
  const std::string what = "map blob '" + name + "'";
  if (!*row) return core::NotFound("there is no " + what);
  const std::string codec = stmt->Text(0);
  const int64_t size = stmt->Int(1);
  const std::string checksum = stmt->Text(2);
  return DecodeStoredBlob(what, codec, size, checksum, stmt->Blob(3));
}

}  // namespace exomap::storage
