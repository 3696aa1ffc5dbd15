#pragma once
// Pieces of the MCAP reader (import/mcap_reader.cc) exposed for tests: the record layer.
// MCAP (mcap.dev spec): magic "\x89MCAP0\r\n", then records of opcode (uint8), length
// (uint64 LE) and body; little-endian integers, strings and byte arrays with a uint32 length
// (a chunk's records with a uint64 one). Chunks hold records compressed with "" (none),
// "zstd" or "lz4" (LZ4 frame format).

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "core/common/status.h"

namespace exomap::import::mcap {

inline constexpr char kMagic[] = "\x89MCAP0\r\n";
inline constexpr size_t kMagicSize = 8;
// Largest chunk (uncompressed) the reader accepts.
inline constexpr uint64_t kMaxChunkBytes = uint64_t{4} << 30;

enum Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kStatistics = 0x0B,
  kDataEnd = 0x0F,
};

// Little-endian fields of one record body; a read past the end sets ok() to false.
class Cursor {
 public:
  Cursor(const char* data, size_t size) : data_(data), size_(size) {}
  uint8_t U8();
  uint16_t U16();
  uint32_t U32();
  uint64_t U64();
  std::string String();               // uint32 length, then bytes
  std::string Bytes(uint64_t n);      // n bytes
  std::string Rest();                 // everything left
  std::string_view View(uint64_t n);  // n bytes, not copied
  bool ok() const { return ok_; }
  size_t remaining() const { return size_ - pos_; }

 private:
  bool Need(uint64_t n);
  const char* data_;
  size_t size_;
  size_t pos_ = 0;
  bool ok_ = true;
};

// A byte buffer that grows without zero-filling and keeps its memory between uses.
class Buffer {
 public:
  char* Reserve(uint64_t n) {
    if (n > capacity_) {
      data_.reset(new char[n]);
      capacity_ = n;
    }
    return data_.get();
  }

 private:
  std::unique_ptr<char[]> data_;
  uint64_t capacity_ = 0;
};

// Decompresses a chunk's records into out[0, uncompressed_size) (see Decompress below).
core::Status DecompressInto(const std::string& compression, std::string_view data, char* out,
                            uint64_t uncompressed_size);

// Decompresses a chunk's records. `compression` is "", "zstd" or "lz4"; any other is an
// "unknown compression" error. The output must be exactly `uncompressed_size` bytes.
core::StatusOr<std::string> Decompress(const std::string& compression, const std::string& data,
                                       uint64_t uncompressed_size);

}  // namespace exomap::import::mcap
