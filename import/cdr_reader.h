#pragma once
// A reader of ROS 2 CDR payloads (OMG CDR version 1, as rmw writes it): a 4-byte
// encapsulation header (0x00 0x00 = big endian, 0x00 0x01 = little endian, then two option
// bytes), then the fields, each primitive aligned to its own size (at most 8) counted from
// the first byte after the header. Strings are a uint32 length that includes the NUL, then
// the bytes and the NUL; sequences a uint32 element count, then the elements.

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/status.h"

namespace exomap::import {

class CdrReader {
 public:
  // Checks the encapsulation header; Status() tells whether it was usable. The reader does
  // not copy `data`, which must outlive it.
  CdrReader(const uint8_t* data, size_t size);

  // The first problem met (header, a read past the end, a bad length), or OK. Every read
  // after a failure returns zero values and keeps the first error.
  const core::Status& status() const { return status_; }
  bool ok() const { return status_.ok(); }

  uint8_t U8(const char* field);
  bool Bool(const char* field) { return U8(field) != 0; }
  uint16_t U16(const char* field);
  uint32_t U32(const char* field);
  int32_t I32(const char* field) { return static_cast<int32_t>(U32(field)); }
  uint64_t U64(const char* field);
  float F32(const char* field);
  double F64(const char* field);
  // A string: length including its NUL terminator (0 is accepted as the empty string).
  std::string String(const char* field);
  // A sequence length, refused when it cannot fit in the bytes left (each element takes at
  // least `min_element_bytes`).
  uint32_t SequenceLength(const char* field, size_t min_element_bytes);
  // `n` raw bytes (a uint8[] sequence's contents).
  std::string Bytes(const char* field, size_t n);
  // `n` consecutive float64 values (a fixed array such as a covariance).
  void F64Array(const char* field, double* out, size_t n);

  size_t offset() const { return pos_; }  // bytes consumed after the 4-byte header
  size_t remaining() const { return size_ - pos_; }

 private:
  // Aligns to `alignment` and makes sure `n` bytes follow; false (with the error) otherwise.
  bool Take(size_t alignment, size_t n, const char* field);
  void Fail(const std::string& message);
  template <typename T>
  T ReadScalar(const char* field);

  const uint8_t* data_ = nullptr;  // the payload after the header
  size_t size_ = 0;
  size_t pos_ = 0;
  bool big_endian_ = false;
  core::Status status_;
};

}  // namespace exomap::import
