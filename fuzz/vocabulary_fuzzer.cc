// Feeds Vocabulary::Deserialize (exomap's own vocabulary blob, as the store keeps it) the
// input; a vocabulary it accepts is used once (WordOf), as place recognition would.
#include <cstdint>
#include <string_view>

#include "core/recognition/vocabulary.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using exomap::core::recognition::Vocabulary;
  auto voc = Vocabulary::Deserialize({reinterpret_cast<const char*>(data), size});
  if (voc.ok()) {
    const uint8_t descriptor[32] = {0x5a, 0xa5, 0xff, 0x00, 0x13};
    (void)voc->WordOf(descriptor);
  }
  return 0;
}
