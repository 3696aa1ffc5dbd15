#include "core/common/blob_header.h"

#include <gtest/gtest.h>

namespace exomap::core {
namespace {

constexpr BlobFormat kTest{"test blob", "EXTB", 3};

TEST(BlobHeader, Crc32IsTheStandardOne) {
  EXPECT_EQ(Crc32("123456789"), 0xCBF43926u);  // the CRC-32 check value
  EXPECT_EQ(Crc32(""), 0u);
}

TEST(BlobHeader, WrapThenUnwrapGivesThePayloadBack) {
  const std::string blob = WrapBlob(kTest, std::string("pay\0load", 8));
  EXPECT_EQ(blob.size(), kBlobHeaderBytes + 8);
  EXPECT_EQ(blob.substr(0, 4), "EXTB");
  EXPECT_EQ(BlobVersion(kTest, blob), 3u);
  StatusOr<std::string_view> payload = UnwrapBlob(kTest, blob);
  ASSERT_TRUE(payload.ok()) << payload.status().message();
  EXPECT_EQ(*payload, std::string_view("pay\0load", 8));
}

TEST(BlobHeader, EmptyPayloadRoundTrips) {
  StatusOr<std::string_view> payload = UnwrapBlob(kTest, WrapBlob(kTest, ""));
  ASSERT_TRUE(payload.ok());
  EXPECT_TRUE(payload->empty());
}

// The error of unwrapping `blob`, which must be DataLoss.
std::string DataLossMessage(std::string_view blob) {
  StatusOr<std::string_view> payload = UnwrapBlob(kTest, blob);
  EXPECT_FALSE(payload.ok());
  EXPECT_EQ(payload.status().code(), StatusCode::kDataLoss);
  return payload.status().message();
}

TEST(BlobHeader, EveryFlippedByteIsDataLoss) {
  const std::string good = WrapBlob(kTest, "some payload bytes");
  for (size_t i = 0; i < good.size(); ++i) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ 0x01);
    const std::string message = DataLossMessage(bad);
    EXPECT_NE(message.find("test blob"), std::string::npos) << message;
  }
}

TEST(BlobHeader, SaysWhatIsWrong) {
  const std::string good = WrapBlob(kTest, "payload");
  EXPECT_NE(DataLossMessage("EXTB").find("truncated header"), std::string::npos);
  EXPECT_NE(DataLossMessage(good.substr(0, good.size() - 1)).find("truncated"), std::string::npos);
  EXPECT_NE(DataLossMessage(good + "x").find("trailing"), std::string::npos);
  EXPECT_NE(DataLossMessage("XXTB" + good.substr(4)).find("bad magic"), std::string::npos);
  std::string other_version = good;
  other_version[4] = 9;
  EXPECT_NE(DataLossMessage(other_version).find("unknown version 9"), std::string::npos);
  std::string flipped_payload = good;
  flipped_payload.back() ^= 0x40;
  EXPECT_NE(DataLossMessage(flipped_payload).find("CRC mismatch"), std::string::npos);
}

// "EXTB", uint32 `version`, `body` and, when `trailer`, a CRC-32 of all of that: the layout
// formats had before the common header.
std::string HeaderlessBlob(uint32_t version, std::string_view body, bool trailer) {
  std::string out = "EXTB";
  out.append(reinterpret_cast<const char*>(&version), 4);
  out.append(body);
  const uint32_t crc = Crc32(out);
  if (trailer) out.append(reinterpret_cast<const char*>(&crc), 4);
  return out;
}

TEST(BlobHeader, BodyIsThePayloadOrTheOlderLayoutsBody) {
  StatusOr<std::string_view> current =
      BlobBody(kTest, WrapBlob(kTest, "body"), 1, HeaderlessLayout::kCrc32Trailer);
  ASSERT_TRUE(current.ok()) << current.status().message();
  EXPECT_EQ(*current, "body");
  const std::string plain = HeaderlessBlob(1, "body", false);
  StatusOr<std::string_view> old = BlobBody(kTest, plain, 1, HeaderlessLayout::kNoChecksum);
  ASSERT_TRUE(old.ok());
  EXPECT_EQ(*old, "body");
  const std::string checked = HeaderlessBlob(1, "body", true);
  old = BlobBody(kTest, checked, 1, HeaderlessLayout::kCrc32Trailer);
  ASSERT_TRUE(old.ok());
  EXPECT_EQ(*old, "body");
}

TEST(BlobHeader, OlderLayoutWithAFlippedByteIsDataLoss) {
  std::string checked = HeaderlessBlob(1, "body", true);
  checked[9] ^= 0x02;
  const Status status = BlobBody(kTest, checked, 1, HeaderlessLayout::kCrc32Trailer).status();
  EXPECT_EQ(status.code(), StatusCode::kDataLoss);
  EXPECT_NE(status.message().find("test blob: CRC mismatch (version 1)"), std::string::npos);
  // A version that is neither the current one nor the older one is unknown.
  EXPECT_NE(BlobBody(kTest, HeaderlessBlob(2, "a body of twenty bytes", true), 1,
                     HeaderlessLayout::kCrc32Trailer)
                .status()
                .message()
                .find("unknown version 2"),
            std::string::npos);
}

TEST(BlobHeader, VersionOfAnotherFormatIsUnknown) {
  const std::string blob = WrapBlob(kTest, "x");
  EXPECT_FALSE(BlobVersion({"other", "EXOT", 3}, blob).has_value());
  EXPECT_FALSE(BlobVersion(kTest, "EXTB").has_value());
}

}  // namespace
}  // namespace exomap::core
