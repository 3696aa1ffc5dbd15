#pragma once
// The header every exomap binary blob starts with (little-endian):
//   magic (4 characters) | format version (uint32) | payload size (uint64) | CRC-32 of the payload (uint32)
// followed by the payload. Readers of formats that had older, header-less versions look at
// BlobVersion first and keep parsing those old bytes as before.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/common/status.h"

namespace exomap::core {

// One blob format: its name in error messages, its magic and the version this build writes.
struct BlobFormat {
  std::string_view kind;   // "roadmap", "SIFT feature blob", ...
  std::string_view magic;  // exactly four characters
  uint32_t version = 0;
};

inline constexpr size_t kBlobHeaderBytes = 4 + 4 + 8 + 4;

// CRC-32 (the zlib / IEEE 802.3 polynomial) of a byte range.
uint32_t Crc32(std::string_view bytes);

// The header of `format` for `payload`, followed by the payload.
std::string WrapBlob(const BlobFormat& format, std::string_view payload);

// The version a blob of `format` says it has: the uint32 after the magic. nullopt when the
// blob is shorter than that or does not start with the format's magic.
std::optional<uint32_t> BlobVersion(const BlobFormat& format, std::string_view blob);

// The payload of a blob that WrapBlob wrote with format.version. DataLoss naming format.kind
// and what is wrong: truncated, bad magic, unknown version, size or CRC mismatch.
StatusOr<std::string_view> UnwrapBlob(const BlobFormat& format, std::string_view blob);

// How a format's blobs were laid out before this header: magic, uint32 version, the body and,
// with kCrc32Trailer, a CRC-32 of all of that.
enum class HeaderlessLayout { kNoChecksum, kCrc32Trailer };

// The body of `blob`: UnwrapBlob's payload, or, when the blob says `headerless_version`, its
// bytes after magic and version in the older `layout` (CRC-checked with kCrc32Trailer:
// DataLoss "<kind>: CRC mismatch (version N)"). The caller parses the body as before.
StatusOr<std::string_view> BlobBody(const BlobFormat& format, std::string_view blob,
                                    uint32_t headerless_version, HeaderlessLayout layout);

}  // namespace exomap::core
