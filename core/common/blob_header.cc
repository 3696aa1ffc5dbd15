#include "core/common/blob_header.h"

#include <zlib.h>

#include <bit>
#include <cstring>

namespace exomap::core {
namespace {

static_assert(std::endian::native == std::endian::little, "blob headers are written by memcpy");

template <typename T>
void Append(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <typename T>
T Read(std::string_view bytes, size_t offset) {
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}

}  // namespace

uint32_t Crc32(std::string_view bytes) {
  const uLong start = crc32_z(0L, Z_NULL, 0);
  return static_cast<uint32_t>(
      crc32_z(start, reinterpret_cast<const Bytef*>(bytes.data()), bytes.size()));
}

std::string WrapBlob(const BlobFormat& format, std::string_view payload) {
  std::string out;
  out.reserve(kBlobHeaderBytes + payload.size());
  out.append(format.magic.substr(0, 4));
  Append<uint32_t>(out, format.version);
  Append<uint64_t>(out, payload.size());
  Append<uint32_t>(out, Crc32(payload));
  out.append(payload);
  return out;
}

std::optional<uint32_t> BlobVersion(const BlobFormat& format, std::string_view blob) {
  if (blob.size() < 8 || blob.substr(0, 4) != format.magic) return std::nullopt;
  return Read<uint32_t>(blob, 4);
}

StatusOr<std::string_view> UnwrapBlob(const BlobFormat& format, std::string_view blob) {
  const std::string kind(format.kind);
  if (blob.size() >= 4 && blob.substr(0, 4) != format.magic) {
    return DataLoss(kind + ": bad magic (not \"" + std::string(format.magic) + "\")");
  }
  if (blob.size() < kBlobHeaderBytes) {
    return DataLoss(kind + ": truncated header (" + std::to_string(blob.size()) + " of " +
                    std::to_string(kBlobHeaderBytes) + " bytes)");
  }
  const auto version = Read<uint32_t>(blob, 4);
  if (version != format.version) {
    return DataLoss(kind + ": unknown version " + std::to_string(version) + " (this build reads " +
                    std::to_string(format.version) + ")");
  }
  const auto size = Read<uint64_t>(blob, 8);
  const std::string_view payload = blob.substr(kBlobHeaderBytes);
  if (payload.size() < size) {
    return DataLoss(kind + ": truncated (" + std::to_string(payload.size()) + " of " +
                    std::to_string(size) + " payload bytes)");
  }
  if (payload.size() > size) {
    return DataLoss(kind + ": " + std::to_string(payload.size() - size) +
                    " trailing bytes after the payload");
  }
  if (Read<uint32_t>(blob, 16) != Crc32(payload)) return DataLoss(kind + ": CRC mismatch");
  return payload;
}

StatusOr<std::string_view> BlobBody(const BlobFormat& format, std::string_view blob,
                                    uint32_t headerless_version, HeaderlessLayout layout) {
  if (BlobVersion(format, blob) != headerless_version) return UnwrapBlob(format, blob);
  if (layout == HeaderlessLayout::kNoChecksum) return blob.substr(8);
  const size_t checked = blob.size() - sizeof(uint32_t);  // BlobVersion saw 8 bytes at least
  if (checked < 8 || Read<uint32_t>(blob, checked) != Crc32(blob.substr(0, checked))) {
    return DataLoss(std::string(format.kind) + ": CRC mismatch (version " +
                    std::to_string(headerless_version) + ")");
  }
  return blob.substr(8, checked - 8);
}

}  // namespace exomap::core
