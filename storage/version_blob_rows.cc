#include "storage/version_blob_rows.h"

#include "storage/blob_codec.h"

namespace exomap::storage {

using core::Status;
using core::StatusOr;

namespace {

std::string BlobName(int64_t version, const std::string& name) {
  return "blob '" + name + "' of map version " + std::to_string(version);
}

StatusOr<bool> VersionExists(Db* db, int64_t version) {
  StatusOr<Stmt> stmt = db->Prepare("SELECT 1 FROM map_versions WHERE version = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, version);
  return stmt->Step();
}

}  // namespace

StatusOr<std::vector<EncodedVersionBlob>> EncodeVersionBlobs(
    const std::map<std::string, std::string>& blobs) {
  std::vector<EncodedVersionBlob> out;
  for (const auto& [name, bytes] : blobs) {
    if (name.empty()) return core::InvalidArgument("a version blob needs a name");
    StatusOr<std::string> compressed = ZlibCompress(bytes);
    if (!compressed.ok()) return compressed.status();
    const std::string sha256 = Sha256Hex(bytes);
    if (sha256.empty()) return core::ResourceExhausted("SHA-256 failed (out of memory?)");
    out.push_back({name, static_cast<int64_t>(bytes.size()), sha256, std::move(compressed).value()});
  }
  return out;
}

Status InsertVersionBlobs(Db* db, int64_t version, const std::vector<EncodedVersionBlob>& blobs) {
  StatusOr<Stmt> stmt = db->Prepare(
      "INSERT INTO version_blobs (version, name, codec, size, sha256, data) "
      "VALUES (?, ?, 'zlib', ?, ?, ?)");
  if (!stmt.ok()) return stmt.status();
  for (const EncodedVersionBlob& blob : blobs) {
    stmt->Reset();
    stmt->Bind(1, version).Bind(2, blob.name).Bind(3, blob.size).Bind(4, blob.sha256);
    stmt->BindBlob(5, blob.stored);
    Status status = stmt->Run();
    if (!status.ok()) {
      return Status(status.code(), "storing " + BlobName(version, blob.name) + ": " +
                                       status.message());
    }
  }
  return Status::Ok();
}

StatusOr<std::string> ReadVersionBlob(Db* db, int64_t version, const std::string& name) {
  StatusOr<Stmt> stmt = db->Prepare(
      "SELECT codec, size, sha256, data FROM version_blobs WHERE version = ? AND name = ?");
  if (!stmt.ok()) return stmt.status();
  stmt->Bind(1, version).Bind(2, name);
  StatusOr<bool> row = stmt->Step();
  if (!row.ok()) return row.status();
  const std::string what = BlobName(version, name);
  if (!*row) {
    StatusOr<bool> exists = VersionExists(db, version);
    if (!exists.ok()) return exists.status();
    if (!*exists) return core::NotFound("no map version " + std::to_string(version));
    return core::NotFound("map version " + std::to_string(version) + " has no blob '" + name +
                          "'");
  }
  const std::string codec = stmt->Text(0);
  const int64_t size = stmt->Int(1);
  const std::string sha256 = stmt->Text(2);
  return DecodeStoredBlob(what, codec, size, sha256, stmt->Blob(3));
}

StatusOr<std::map<int64_t, std::vector<std::string>>> ReadVersionBlobNames(Db* db) {
  StatusOr<Stmt> stmt = db->Prepare("SELECT version, name FROM version_blobs ORDER BY version, name");
  if (!stmt.ok()) return stmt.status();
  std::map<int64_t, std::vector<std::string>> names;
  Status read = stmt->ForEachRow([&](const Stmt& r) {
    names[r.Int(0)].push_back(r.Text(1));
    return Status::Ok();
  });
  if (!read.ok()) return read;
  return names;
}

}  // namespace exomap::storage
