// PCD reading: ascii, binary and binary_compressed (LZF) clouds give the same points.

#include "core/io/pcd.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cstring>
#include <filesystem>

#include "tests/missing_data.h"

namespace exomap::core {
namespace {

std::string Header(const std::string& fields, const std::string& sizes, const std::string& types, int points,
                   const std::string& data) {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " + sizes + "\nTYPE " + types +
         "\nCOUNT 1 1 1 1\nWIDTH " + std::to_string(points) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
         std::to_string(points) + "\nDATA " + data + "\n";
}

TEST(PcdTest, AsciiWithExtraField) {
  const std::string bytes = Header("x y z intensity", "4 4 4 4", "F F F F", 2, "ascii") +
                            "1 2 3 9\n-1.5 0.25 1e2 7\n";
  const auto cloud = ParsePcd(bytes, "mem");
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  ASSERT_EQ(cloud->size(), 2u);
  EXPECT_EQ((*cloud)[1], Eigen::Vector3d(-1.5, 0.25, 100));
}

TEST(PcdTest, BinaryWithDoubleAndLeadingField) {
  std::string bytes = Header("rgb x y z", "4 8 8 8", "U F F F", 1, "binary");
  const uint32_t rgb = 0xffffff;
  const double xyz[3] = {500000.25, 5400000.5, 12.125};
  bytes.append(reinterpret_cast<const char*>(&rgb), 4);
  bytes.append(reinterpret_cast<const char*>(xyz), 24);
  const auto cloud = ParsePcd(bytes, "mem");
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  EXPECT_EQ((*cloud)[0], Eigen::Vector3d(500000.25, 5400000.5, 12.125));
}

TEST(PcdTest, BinaryCompressedLiteralAndBackReference) {
  // Two points (x y z float, field after field): x = {1, 1}, y = {2, 2}, z = {3, 3}.
  const float raw[6] = {1, 1, 2, 2, 3, 3};
  std::string plain(reinterpret_cast<const char*>(raw), 24);
  // Plus a 1-byte padding field "_" (2 bytes in all). LZF: a literal run of 4 bytes (x0),
  // a back reference copying them (x1), then an 18-byte literal for the rest.
  std::string bytes = Header("x y z _", "4 4 4 1", "F F F U", 2, "binary_compressed");
  std::string raw_all = plain + std::string(2, '\0');
  std::string lzf_all;
  lzf_all += static_cast<char>(3);
  lzf_all += raw_all.substr(0, 4);
  lzf_all += static_cast<char>((2 << 5) | 0);
  lzf_all += static_cast<char>(3);
  lzf_all += static_cast<char>(17);
  lzf_all += raw_all.substr(8, 18);
  const uint32_t sizes[2] = {static_cast<uint32_t>(lzf_all.size()), static_cast<uint32_t>(raw_all.size())};
  bytes.append(reinterpret_cast<const char*>(sizes), 8);
  bytes += lzf_all;
  const auto cloud = ParsePcd(bytes, "mem");
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  ASSERT_EQ(cloud->size(), 2u);
  EXPECT_EQ((*cloud)[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ((*cloud)[1], Eigen::Vector3d(1, 2, 3));
}

TEST(PcdTest, ErrorsNameTheProblem) {
  EXPECT_FALSE(ParsePcd("VERSION 0.7\n", "mem").ok());
  const auto no_z = ParsePcd(Header("x y w q", "4 4 4 4", "F F F F", 0, "ascii"), "mem");
  ASSERT_FALSE(no_z.ok());
  EXPECT_NE(no_z.status().message().find("no field z"), std::string::npos);
  const auto truncated = ParsePcd(Header("x y z q", "4 4 4 4", "F F F F", 3, "binary") + "abc", "mem");
  EXPECT_FALSE(truncated.ok());
  EXPECT_EQ(ReadPcd("/nonexistent.pcd").status().code(), StatusCode::kNotFound);
}

// A header of float x y z and `points` points (any number, unlike Header's int).
std::string XyzHeader(const std::string& points, const std::string& data) {
  return "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + points +
         "\nHEIGHT 1\nPOINTS " + points + "\nDATA " + data + "\n";
}

TEST(PcdTest, PointCountsBeyondTheFileAreRefusedBeforeAllocating) {
  struct Case {
    std::string bytes, expected;
  };
  const std::string ten13 = "10000000000000";
  const std::string wraps = "1537228672809129302";  // * 12 bytes wraps around 2^64 to 8
  const Case cases[] = {
      {XyzHeader(ten13, "ascii") + "1 2 3\n", "declares 10000000000000 points of at least 6 bytes each"},
      {XyzHeader(ten13, "binary") + std::string(12, '\0'), "declares 10000000000000 points of at least 12 bytes"},
      {XyzHeader(wraps, "binary") + std::string(12, '\0'), "declares " + wraps + " points"},
  };
  for (const Case& c : cases) {
    const auto cloud = ParsePcd(c.bytes, "big.pcd");
    ASSERT_FALSE(cloud.ok()) << c.expected;
    EXPECT_EQ(cloud.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(cloud.status().message().find("big.pcd: "), std::string::npos) << cloud.status().message();
    EXPECT_NE(cloud.status().message().find(c.expected), std::string::npos) << cloud.status().message();
    EXPECT_NE(cloud.status().message().find("the file has " + std::to_string(c.bytes.size()) + " bytes"),
              std::string::npos)
        << cloud.status().message();
  }
}

TEST(PcdTest, CompressedRawSizesBeyondWhatTheDataCanHoldAreRefused) {
  // 333333333 points of 12 bytes: a raw size of 3999999996 bytes from 3 compressed bytes.
  std::string bytes = XyzHeader("333333333", "binary_compressed");
  const uint32_t sizes[2] = {3, 3999999996u};
  bytes.append(reinterpret_cast<const char*>(sizes), 8);
  bytes += std::string(3, '\0');
  const auto cloud = ParsePcd(bytes, "big.pcd");
  ASSERT_FALSE(cloud.ok());
  EXPECT_EQ(cloud.status().message(),
            "big.pcd: compressed data of 3 bytes cannot hold the 3999999996 bytes of 333333333 points");
}

TEST(PcdTest, ReadsTheRealCompressedScans) {
  const std::filesystem::path path = exomap::testing::RealData() / "terrain/samp11-utm.pcd";
  if (const auto missing = exomap::testing::MissingData({path}); !missing.empty()) GTEST_SKIP() << missing;
  const auto cloud = ReadPcd(path);
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  EXPECT_EQ(cloud->size(), 38010u);  // the file's POINTS
  Eigen::AlignedBox3d box;
  for (const auto& p : *cloud) box.extend(p);
  // An ISPRS site is a few hundred metres across and tens of metres high.
  EXPECT_LT((box.max() - box.min()).head<2>().maxCoeff(), 1000.0);
  EXPECT_GT((box.max() - box.min()).head<2>().minCoeff(), 50.0);
  EXPECT_LT(box.max().z() - box.min().z(), 200.0);
}

// Found by fuzz_pcd (docs/fuzzing.md): an ascii header with POINTS 0 and a huge COUNT made the
// parser allocate COUNT doubles (1.6 GB here) for the values of a point it never reads.
TEST(PcdTest, ZeroPointsWithHugeCountAllocatesNothing) {
  const std::string bytes =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 200000000\nWIDTH 0\n"
      "HEIGHT 1\nPOINTS 0\nDATA ascii\n";
  const auto cloud = ParsePcd(bytes, "mem");
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  EXPECT_TRUE(cloud->empty());
}

}  // namespace
}  // namespace exomap::core
