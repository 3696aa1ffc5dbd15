// Feeds core::ParsePcd (PCD v0.7, ascii, binary and binary_compressed) the input as a file.
#include <cstdint>
#include <string>

#include "core/io/pcd.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)exomap::core::ParsePcd(std::string(reinterpret_cast<const char*>(data), size), "fuzz.pcd");
  return 0;
}
