#pragma once
// Rows of the version_blobs table: a map version's named blobs (octrees, elevation map,
// roadmap), zlib-compressed, with the size and SHA-256 of the original bytes, verified when
// read. Callers hold the transaction or read snapshot.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "storage/sqlite_db.h"

namespace exomap::storage {

// A version blob compressed and checksummed, ready to insert (computed outside any lock).
struct EncodedVersionBlob {
  std::string name;
  int64_t size = 0;     // original bytes
  std::string sha256;   // of the original bytes
  std::string stored;   // zlib-compressed bytes
};

// Compresses and checksums every blob; kInvalidArgument on an empty name.
core::StatusOr<std::vector<EncodedVersionBlob>> EncodeVersionBlobs(
    const std::map<std::string, std::string>& blobs);

// Inserts the blobs of `version` (which must be stored).
core::Status InsertVersionBlobs(Db* db, int64_t version,
                                const std::vector<EncodedVersionBlob>& blobs);

// Reads, inflates and verifies one blob: kNotFound naming what is absent (no such version,
// or the version has no such blob), kDataLoss naming the blob when its bytes are corrupt.
core::StatusOr<std::string> ReadVersionBlob(Db* db, int64_t version, const std::string& name);

// The blob names of every version that has blobs, each list sorted.
core::StatusOr<std::map<int64_t, std::vector<std::string>>> ReadVersionBlobNames(Db* db);

}  // namespace exomap::storage
