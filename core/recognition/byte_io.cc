#include "core/recognition/byte_io.h"

#include "core/common/blob_header.h"

namespace exomap::core::recognition {

bool CheckCrcTrailer(std::string_view blob, std::string_view* payload) {
  if (blob.size() < sizeof(uint32_t)) return false;
  *payload = blob.substr(0, blob.size() - sizeof(uint32_t));
  uint32_t stored = 0;
  std::memcpy(&stored, blob.data() + payload->size(), sizeof(stored));
  return stored == core::Crc32(*payload);
}

void AppendCrcTrailer(std::string* blob) {
  const uint32_t crc = core::Crc32(*blob);
  ByteWriter(blob).Put(crc);
}

}  // namespace exomap::core::recognition
