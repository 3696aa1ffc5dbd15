// Feeds Vocabulary::Deserialize (exomap's own vocabulary blob, as the store keeps it) the
// input as it is, then with a CRC-32 trailer that matches it appended, so that mutations get
// past the checksum into the header and array parsing (the seeds are blobs without their
// trailer). A vocabulary it accepts is used once (WordOf), as place recognition would.
#include <cstdint>
#include <string>

#include "core/recognition/byte_io.h"
#include "core/recognition/vocabulary.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using exomap::core::recognition::Vocabulary;
  std::string blob(reinterpret_cast<const char*>(data), size);
  (void)Vocabulary::Deserialize(blob);
  exomap::core::recognition::AppendCrcTrailer(&blob);
  auto voc = Vocabulary::Deserialize(blob);
  if (voc.ok()) {
    const uint8_t descriptor[32] = {0x5a, 0xa5, 0xff, 0x00, 0x13};
    (void)voc->WordOf(descriptor);
  }
  return 0;
}
