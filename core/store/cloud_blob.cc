#include "core/store/cloud_blob.h"

#include <bit>
#include <cstdint>
#include <cstring>

namespace exomap::core {
namespace {

uint32_t ToLittleEndian(uint32_t v) {
  if constexpr (std::endian::native == std::endian::little) {
    return v;
  } else {
    return __builtin_bswap32(v);
  }
}

}  // namespace

std::string EncodeCloudBlob(const std::vector<Eigen::Vector3f>& cloud) {
  std::string out(cloud.size() * 12, '\0');
  char* p = out.data();
  for (const Eigen::Vector3f& point : cloud) {
    for (int k = 0; k < 3; ++k) {
      uint32_t bits = ToLittleEndian(std::bit_cast<uint32_t>(point[k]));
      std::memcpy(p, &bits, 4);
      p += 4;
    }
  }
  return out;
}

StatusOr<std::vector<Eigen::Vector3f>> DecodeCloudBlob(std::string_view bytes) {
  if (bytes.size() % 12 != 0) {
    return InvalidArgument("a cloud blob holds 12 bytes per point; got " +
                           std::to_string(bytes.size()) + " bytes");
  }
  std::vector<Eigen::Vector3f> cloud(bytes.size() / 12);
  const char* p = bytes.data();
  for (Eigen::Vector3f& point : cloud) {
    for (int k = 0; k < 3; ++k) {
      uint32_t bits = 0;
      std::memcpy(&bits, p, 4);
      point[k] = std::bit_cast<float>(ToLittleEndian(bits));
      p += 4;
    }
  }
  return cloud;
}

}  // namespace exomap::core
