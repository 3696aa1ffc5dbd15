// Clouds and compressed blobs come back exactly as stored, and damaged bytes are reported
// as data loss instead of being returned.

#include "storage/blob_codec.h"

#include <gtest/gtest.h>

#include <limits>

#include "core/store/cloud_blob.h"
#include "tests/storage/store_test_util.h"

namespace exomap::storage {
namespace {

TEST(BlobCodecTest, CloudRoundTripIsExact) {
  const std::vector<Eigen::Vector3f> cloud = {
      {0.f, -0.f, 1.f}, {1e-30f, 3.4e38f, -2.5f}, {std::numeric_limits<float>::min(), 7, 8}};
  const std::string bytes = core::EncodeCloudBlob(cloud);
  EXPECT_EQ(bytes.size(), 36u);
  auto decoded = core::DecodeCloudBlob(bytes);
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(*decoded, cloud);
  EXPECT_EQ(bytes.substr(8, 4), std::string("\x00\x00\x80\x3f", 4)) << "little-endian 1.0f";
  EXPECT_EQ(core::DecodeCloudBlob(bytes.substr(0, 35)).status().code(),
            core::StatusCode::kInvalidArgument);
}

TEST(BlobCodecTest, ZlibRoundTripAndDamage) {
  const std::string data = std::string(10000, 'a') + testing::RandomBytes(1000, 3);
  auto packed = ZlibCompress(data);
  ASSERT_TRUE(packed.ok());
  EXPECT_LT(packed->size(), data.size() / 2);
  auto unpacked = ZlibUncompress(*packed, static_cast<int64_t>(data.size()));
  ASSERT_TRUE(unpacked.ok());
  EXPECT_EQ(*unpacked, data);
  EXPECT_EQ(ZlibUncompress(*packed, 10).status().code(), core::StatusCode::kDataLoss);
  EXPECT_EQ(ZlibUncompress(*packed, 20000).status().code(), core::StatusCode::kDataLoss);
  std::string damaged = *packed;
  damaged[damaged.size() / 2] ^= 0x55;
  EXPECT_EQ(ZlibUncompress(damaged, static_cast<int64_t>(data.size())).status().code(),
            core::StatusCode::kDataLoss);
  auto empty = ZlibCompress("");
  ASSERT_TRUE(empty.ok());
  auto empty_back = ZlibUncompress(*empty, 0);
  ASSERT_TRUE(empty_back.ok());
  EXPECT_TRUE(empty_back->empty());
}

TEST(BlobCodecTest, Sha256MatchesKnownVector) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

}  // namespace
}  // namespace exomap::storage
