#include "storage/blob_codec.h"

#include <openssl/evp.h>
#include <zlib.h>

#include <cstring>
#include <memory>

namespace exomap::storage {

std::string Sha256Hex(std::string_view bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  // EVP_Digest is a one-shot init/update/final; it fails only on allocation failure.
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) != 1) {
    return std::string();
  }
  static const char kHex[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * length);
  for (unsigned int i = 0; i < length; ++i) {
    hex.push_back(kHex[digest[i] >> 4]);
    hex.push_back(kHex[digest[i] & 0xf]);
  }
  return hex;
}

core::StatusOr<std::string> ZlibCompress(std::string_view bytes, int level) {
  uLongf bound = compressBound(static_cast<uLong>(bytes.size()));
  std::string out(bound, '\0');
  int rc = compress2(reinterpret_cast<Bytef*>(out.data()), &bound,
                     reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uLong>(bytes.size()),
                     level);
  if (rc != Z_OK) return core::Internal("zlib compress2 failed with code " + std::to_string(rc));
  out.resize(bound);
  return out;
}

core::StatusOr<std::string> ZlibUncompress(std::string_view compressed, int64_t expected_size) {
  if (expected_size < 0) return core::DataLoss("negative uncompressed size recorded");
  std::string out(static_cast<size_t>(expected_size), '\0');
  uLongf length = static_cast<uLongf>(expected_size);
  // uncompress() wants a non-null destination even for an empty result.
  Bytef empty = 0;
  Bytef* dest = expected_size == 0 ? &empty : reinterpret_cast<Bytef*>(out.data());
  int rc = uncompress(dest, &length, reinterpret_cast<const Bytef*>(compressed.data()),
                      static_cast<uLong>(compressed.size()));
  if (rc != Z_OK) {
    return core::DataLoss(std::string("zlib data does not inflate (") +
                          (rc == Z_BUF_ERROR ? "longer than recorded" : "corrupt stream") + ")");
  }
  if (static_cast<int64_t>(length) != expected_size) {
    return core::DataLoss("zlib data inflates to " + std::to_string(length) + " bytes, " +
                          std::to_string(expected_size) + " recorded");
  }
  return out;
}


core::StatusOr<std::string> DecodeStoredBlob(const std::string& what, const std::string& codec,
                                             int64_t size, const std::string& sha256,
                                             std::string stored) {
  if (codec == "zlib") {
    core::StatusOr<std::string> inflated = ZlibUncompress(stored, size);
    if (!inflated.ok()) {
      return core::Status(inflated.status().code(),
                          what + " is corrupt: " + inflated.status().message());
    }
    stored = std::move(inflated).value();
  } else if (codec != "raw") {
    return core::DataLoss(what + " has unknown codec '" + codec + "'");
  }
  if (static_cast<int64_t>(stored.size()) != size || Sha256Hex(stored) != sha256) {
    return core::DataLoss(what + " is corrupt: its bytes do not match the stored SHA-256 " +
                          sha256);
  }
  return stored;
}

}  // namespace exomap::storage
