#pragma once
// A minimal CDR writer for tests: the mirror of import/cdr_reader.h, so that tests can build
// payloads field by field (and break them on purpose).

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>

namespace exomap::import::testing {

class CdrWriter {
 public:
  explicit CdrWriter(bool big_endian = false) : big_endian_(big_endian) {}
  void U8(uint8_t v) { Scalar(v); }
  void U32(uint32_t v) { Scalar(v); }
  void I32(int32_t v) { Scalar(v); }
  void F64(double v) { Scalar(v); }
  void String(const std::string& s) {
    U32(static_cast<uint32_t>(s.size() + 1));
    body_ += s;
    body_ += '\0';
  }
  void Bytes(const std::string& s) {
    U32(static_cast<uint32_t>(s.size()));
    body_ += s;
  }
  void Header(int32_t sec, uint32_t nsec, const std::string& frame) {
    I32(sec);
    U32(nsec);
    String(frame);
  }
  // The payload with its encapsulation header.
  std::string Payload() const {
    return std::string("\x00", 1) + (big_endian_ ? '\x00' : '\x01') + std::string(2, '\0') + body_;
  }

 private:
  template <typename T>
  void Scalar(T v) {
    while (body_.size() % sizeof(T)) body_ += '\0';
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big_endian_ == (std::endian::native == std::endian::little)) {
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
    body_.append(b, sizeof(T));
  }
  bool big_endian_;
  std::string body_;
};

}  // namespace exomap::import::testing
