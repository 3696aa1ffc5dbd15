#include "core/common/uuid.h"

#include <gtest/gtest.h>

namespace exomap::core {
namespace {

TEST(UuidTest, FormatsTheBytesAsAVersion4Uuid) {
  std::array<uint8_t, 16> bytes;
  for (int i = 0; i < 16; ++i) bytes[i] = static_cast<uint8_t>(0x11 * (i % 16));
  // Byte 6 keeps its low nibble under version 4; byte 8 its low 6 bits under variant 10.
  EXPECT_EQ(UuidFromBytes(bytes), "00112233-4455-4677-8899-aabbccddeeff");
  bytes.fill(0xff);
  EXPECT_EQ(UuidFromBytes(bytes), "ffffffff-ffff-4fff-bfff-ffffffffffff");
}

}  // namespace
}  // namespace exomap::core
