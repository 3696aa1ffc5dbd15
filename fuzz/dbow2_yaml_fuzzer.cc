// Feeds ParseDbow2YamlVocabulary (DBoW2's YAML vocabulary text, after gunzip) the input, with
// the early-DBoW3 layout converted (the default) or refused (input's first byte odd).
#include <cstdint>
#include <string_view>

#include "core/recognition/dbow2_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace exomap::core::recognition;
  Dbow2YamlOptions options;
  options.convert_early_dbow3 = size == 0 || (data[0] & 1) == 0;
  auto r = ParseDbow2YamlVocabulary({reinterpret_cast<const char*>(data), size}, options);
  if (r.ok()) {
    const uint8_t descriptor[32] = {0x5a, 0xa5, 0xff, 0x00, 0x13};
    (void)r->vocabulary.WordOf(descriptor);
  }
  return 0;
}
