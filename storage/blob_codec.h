#pragma once
// How blob bytes are encoded in the store: SHA-256 checksums and zlib compression. (The
// float32 xyz layout of a point-cloud blob is core's: core/store/cloud_blob.h.)

#include <cstdint>
#include <string>
#include <string_view>

#include "core/common/status.h"

namespace exomap::storage {

// Returns the lower-case hex SHA-256 of `bytes` (64 characters).
std::string Sha256Hex(std::string_view bytes);

// Returns `bytes` compressed with zlib (compress2); kInternal if zlib fails.
core::StatusOr<std::string> ZlibCompress(std::string_view bytes, int level = 6);

// Returns the `expected_size` bytes that `compressed` inflates to; kDataLoss when the data
// is not valid zlib or inflates to another size.
core::StatusOr<std::string> ZlibUncompress(std::string_view compressed, int64_t expected_size);

// The original bytes of a stored blob row (codec "zlib" or "raw", original size, hex
// SHA-256 of the original): kDataLoss naming `what` when they do not inflate or do not match.
core::StatusOr<std::string> DecodeStoredBlob(const std::string& what, const std::string& codec,
                                             int64_t size, const std::string& sha256,
                                             std::string stored);

}  // namespace exomap::storage
