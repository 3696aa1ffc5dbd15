#pragma once
// Little-endian append/read helpers for the recognition blobs (ORB features, BoW
// vectors, vocabularies). Internal to core/recognition.

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

namespace exomap::core::recognition {

static_assert(std::endian::native == std::endian::little,
              "recognition blobs are written little-endian by memcpy");

// Appends the raw bytes of trivially copyable values to a string.
class ByteWriter {
 public:
  explicit ByteWriter(std::string* out) : out_(out) {}
  template <typename T>
  void Put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_->append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  // Appends n bytes from p.
  void PutBytes(const void* p, size_t n) { out_->append(static_cast<const char*>(p), n); }

 private:
  std::string* out_;
};

// Reads values back in order; every read reports whether enough bytes remained.
class ByteReader {
 public:
  explicit ByteReader(std::string_view in) : in_(in) {}
  template <typename T>
  bool Get(T* value) {
    static_assert(std::is_trivially_copyable_v<T>);
    return GetBytes(value, sizeof(T));
  }
  // Copies n bytes into p; false (and nothing read) when fewer remain.
  bool GetBytes(void* p, size_t n) {
    if (in_.size() - pos_ < n) return false;
    if (n > 0) std::memcpy(p, in_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  size_t remaining() const { return in_.size() - pos_; }

 private:
  std::string_view in_;
  size_t pos_ = 0;
};

// Splits a blob into payload and its 4-byte CRC-32 trailer (core::Crc32); false when they
// disagree. The layout of the recognition blobs before they had a core/common blob header.
bool CheckCrcTrailer(std::string_view blob, std::string_view* payload);

// Appends the CRC-32 of everything in *blob to it.
void AppendCrcTrailer(std::string* blob);

}  // namespace exomap::core::recognition
