#pragma once
// Session ids: RFC 4122 version 4 UUIDs ("xxxxxxxx-xxxx-4xxx-yxxx-xxxxxxxxxxxx", lowercase),
// made from 16 bytes of whatever source the caller trusts (random, a seed, a hash).

#include <array>
#include <cstdint>
#include <string>

namespace exomap::core {

// The bytes as a version 4 UUID: the version and variant bits are set, the rest kept.
std::string UuidFromBytes(std::array<uint8_t, 16> bytes);

}  // namespace exomap::core
