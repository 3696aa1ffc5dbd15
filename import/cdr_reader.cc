#include "import/cdr_reader.h"

#include <bit>
#include <cstdio>
#include <cstring>

namespace exomap::import {

CdrReader::CdrReader(const uint8_t* data, size_t size) {
  if (size < 4) {
    Fail("payload of " + std::to_string(size) + " bytes is shorter than the 4-byte CDR header");
    return;
  }
  if (data[0] != 0 || data[1] > 1) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "unknown encoding: CDR header %02x %02x", data[0], data[1]);
    Fail(std::string(buf) +
         " (only plain CDR, 00 00 big endian or 00 01 little endian, is supported)");
    return;
  }
  big_endian_ = data[1] == 0;
  data_ = data + 4;
  size_ = size - 4;
}

void CdrReader::Fail(const std::string& message) {
  if (status_.ok()) status_ = core::InvalidArgument("CDR: " + message);
}

bool CdrReader::Take(size_t alignment, size_t n, const char* field) {
  if (!status_.ok()) return false;
  size_t aligned = (pos_ + alignment - 1) / alignment * alignment;
  if (aligned > size_ || n > size_ - aligned) {
    Fail(std::string("field ") + field + ": needs " + std::to_string(n) + " bytes at offset " +
         std::to_string(aligned) + " but the payload has " + std::to_string(size_) +
         " (truncated message or bad length)");
    return false;
  }
  pos_ = aligned;
  return true;
}

template <typename T>
T CdrReader::ReadScalar(const char* field) {
  if (!Take(sizeof(T), sizeof(T), field)) return T{};
  uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, data_ + pos_, sizeof(T));
  pos_ += sizeof(T);
  const bool host_little = std::endian::native == std::endian::little;
  if (big_endian_ == host_little) {
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  }
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

uint8_t CdrReader::U8(const char* field) { return ReadScalar<uint8_t>(field); }
uint16_t CdrReader::U16(const char* field) { return ReadScalar<uint16_t>(field); }
uint32_t CdrReader::U32(const char* field) { return ReadScalar<uint32_t>(field); }
uint64_t CdrReader::U64(const char* field) { return ReadScalar<uint64_t>(field); }
float CdrReader::F32(const char* field) { return ReadScalar<float>(field); }
double CdrReader::F64(const char* field) { return ReadScalar<double>(field); }

std::string CdrReader::String(const char* field) {
  const uint32_t length = U32(field);
  if (!status_.ok() || length == 0) return "";
  if (length > remaining()) {
    Fail(std::string("field ") + field + ": string length " + std::to_string(length) +
         " exceeds the " + std::to_string(remaining()) + " bytes left");
    return "";
  }
  if (data_[pos_ + length - 1] != 0) {
    Fail(std::string("field ") + field + ": string of length " + std::to_string(length) +
         " does not end in NUL");
    return "";
  }
  std::string s(reinterpret_cast<const char*>(data_ + pos_), length - 1);
  pos_ += length;
  return s;
}

uint32_t CdrReader::SequenceLength(const char* field, size_t min_element_bytes) {
  const uint32_t n = U32(field);
  if (!status_.ok()) return 0;
  if (min_element_bytes > 0 && n > remaining() / min_element_bytes) {
    Fail(std::string("field ") + field + ": sequence of " + std::to_string(n) +
         " elements cannot fit in the " + std::to_string(remaining()) + " bytes left");
    return 0;
  }
  return n;
}

std::string CdrReader::Bytes(const char* field, size_t n) {
  if (!Take(1, n, field)) return "";
  std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
  pos_ += n;
  return s;
}

void CdrReader::F64Array(const char* field, double* out, size_t n) {
  for (size_t i = 0; i < n; ++i) out[i] = F64(field);
}

}  // namespace exomap::import
