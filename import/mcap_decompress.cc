// MCAP chunk decompression with Debian's libzstd and liblz4 (frame format).

#include <lz4frame.h>
#include <zstd.h>

#include <cstring>

#include "import/mcap_reader.h"

namespace exomap::import::mcap {
namespace {

core::Status Zstd(std::string_view data, char* out, uint64_t size) {
  const size_t n = ZSTD_decompress(out, size, data.data(), data.size());
  if (ZSTD_isError(n)) return core::InvalidArgument(std::string("zstd: ") + ZSTD_getErrorName(n));
  if (n != size) {
    return core::InvalidArgument("zstd: " + std::to_string(n) + " bytes decompressed, chunk says " +
                                 std::to_string(size));
  }
  return core::Status::Ok();
}

core::Status Lz4(std::string_view data, char* out, uint64_t size) {
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) {
    return core::Internal("lz4: cannot create a decompression context");
  }
  size_t in_pos = 0, out_pos = 0, hint = 1;
  while (hint != 0 && in_pos < data.size()) {
    size_t in_n = data.size() - in_pos, out_n = size - out_pos;
    hint = LZ4F_decompress(ctx, out + out_pos, &out_n, data.data() + in_pos, &in_n, nullptr);
    if (LZ4F_isError(hint)) {
      const std::string name = LZ4F_getErrorName(hint);
      LZ4F_freeDecompressionContext(ctx);
      return core::InvalidArgument("lz4: " + name);
    }
    in_pos += in_n;
    out_pos += out_n;
    if (in_n == 0 && out_n == 0) break;  // no progress: output full or input exhausted
  }
  LZ4F_freeDecompressionContext(ctx);
  if (hint != 0 || out_pos != size) {
    return core::InvalidArgument("lz4: frame ends early or holds " + std::to_string(out_pos) +
                                 " bytes where the chunk says " + std::to_string(size));
  }
  return core::Status::Ok();
}

}  // namespace

core::Status DecompressInto(const std::string& compression, std::string_view data, char* out,
                            uint64_t uncompressed_size) {
  if (compression.empty()) {
    if (data.size() != uncompressed_size) {
      return core::InvalidArgument("uncompressed chunk of " + std::to_string(data.size()) +
                                   " bytes, its header says " + std::to_string(uncompressed_size));
    }
    std::memcpy(out, data.data(), data.size());
    return core::Status::Ok();
  }
  if (compression == "zstd") return Zstd(data, out, uncompressed_size);
  if (compression == "lz4") return Lz4(data, out, uncompressed_size);
  return core::InvalidArgument("unknown compression '" + compression +
                               "' (supported: none, zstd, lz4)");
}

core::StatusOr<std::string> Decompress(const std::string& compression, const std::string& data,
                                       uint64_t uncompressed_size) {
  if (uncompressed_size > kMaxChunkBytes) {
    return core::ResourceExhausted("chunk claims " + std::to_string(uncompressed_size) +
                                   " uncompressed bytes (over 4 GiB)");
  }
  std::string out(uncompressed_size, '\0');
  EXOMAP_RETURN_IF_ERROR(DecompressInto(compression, data, out.data(), uncompressed_size));
  return out;
}

}  // namespace exomap::import::mcap
