// Feeds core::ParseG2o the input as a graph.g2o text.
#include <cstdint>
#include <sstream>
#include <string>

#include "core/io/g2o.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  (void)exomap::core::ParseG2o(in, "fuzz.g2o");
  return 0;
}
