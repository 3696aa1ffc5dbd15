// PCD reading: ascii, binary and binary_compressed (LZF) clouds give the same points.

#include "core/io/pcd.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cstring>
#include <filesystem>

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

TEST(PcdTest, ReadsTheRealCompressedScans) {
  const auto path = std::filesystem::path(EXOMAP_SOURCE_DIR) / "../shared/data/terrain/samp11-utm.pcd";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared data absent: " << path;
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

}  // namespace
}  // namespace exomap::core
