// Feeds Vocabulary::Deserialize (exomap's own vocabulary blob, as the store keeps it) the
// input three ways: as it is; as the body of a current blob (the common header, "EXVC"
// version 2, with a size and CRC-32 that match it); and as an old version-1 blob (a CRC-32
// trailer that matches it appended). So mutations get past the checksums into the header
// and array parsing of both layouts (the seeds are blob bodies). A vocabulary it accepts is
// used once (WordOf), as place recognition would.
#include <cstdint>
#include <string>

#include "core/common/blob_header.h"
#include "core/recognition/byte_io.h"
#include "core/recognition/vocabulary.h"

namespace {

// Uses a vocabulary Deserialize accepted, as place recognition would.
void UseIfAccepted(const std::string& blob) {
  auto voc = exomap::core::recognition::Vocabulary::Deserialize(blob);
  if (!voc.ok()) return;
  const uint8_t descriptor[32] = {0x5a, 0xa5, 0xff, 0x00, 0x13};
  (void)voc->WordOf(descriptor);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  UseIfAccepted(input);
  UseIfAccepted(exomap::core::WrapBlob({"exomap vocabulary", "EXVC", 2}, input));
  std::string old_layout = input;
  exomap::core::recognition::AppendCrcTrailer(&old_layout);
  UseIfAccepted(old_layout);
  return 0;
}
