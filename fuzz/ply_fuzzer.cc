// Feeds core::ParsePly (ascii and binary_little_endian PLY) the input as a file's bytes.
#include <cstdint>
#include <string>

#include "core/io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)exomap::core::ParsePly(std::string(reinterpret_cast<const char*>(data), size), "fuzz.ply");
  return 0;
}
