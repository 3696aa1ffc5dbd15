#include "core/io/ply.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

namespace exomap::core {
namespace {

using ::testing::HasSubstr;

std::filesystem::path TempPath(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::filesystem::temp_directory_path() /
         (std::string("exomap_ply_") + info->name() + "_" + name);
}

void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

template <typename T>
void Append(std::string* out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // the test machine is little-endian (x86-64)
  out->append(bytes, sizeof(T));
}

std::vector<Eigen::Vector3f> SomePoints() {
  return {{0.f, 0.f, 0.f}, {1.5f, -2.25f, 3.125f}, {1e-7f, 12345.678f, -0.001f}};
}

TEST(PlyTest, BinaryRoundTripKeepsPointsAndLabels) {
  const auto path = TempPath("cloud.ply");
  const std::vector<int32_t> labels = {0, -7, 2000000};
  ASSERT_TRUE(WritePly(path, SomePoints(), labels).ok());
  StatusOr<LabeledCloud> cloud = ReadPly(path);
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  EXPECT_EQ(cloud->points, SomePoints());  // float32 is stored exactly
  EXPECT_EQ(cloud->labels, labels);
  std::filesystem::remove(path);
}

TEST(PlyTest, BinaryRoundTripWithoutLabels) {
  const auto path = TempPath("cloud.ply");
  ASSERT_TRUE(WritePly(path, SomePoints()).ok());
  StatusOr<LabeledCloud> cloud = ReadPly(path);
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  EXPECT_EQ(cloud->points, SomePoints());
  EXPECT_TRUE(cloud->labels.empty());
  std::filesystem::remove(path);
}

TEST(PlyTest, EmptyCloudRoundTrips) {
  StatusOr<LabeledCloud> cloud = ParsePly(EncodePly({}), "empty.ply");
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  EXPECT_TRUE(cloud->points.empty());
}

TEST(PlyTest, WriteRefusesLabelsOfAnotherLength) {
  Status s = WritePly(TempPath("x.ply"), SomePoints(), {1, 2});
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("2 labels for 3 points"));
}

TEST(PlyTest, ReadsAsciiWithExtraPropertiesAndFaces) {
  const auto path = TempPath("ascii.ply");
  WriteText(path,
            "ply\r\nformat ascii 1.0\r\ncomment made by a test\r\n"
            "element vertex 3\r\nproperty float x\r\nproperty float nx\r\n"
            "property double y\r\nproperty float z\r\nproperty uchar red\r\n"
            "property short label\r\nelement face 1\r\n"
            "property list uchar int vertex_indices\r\nend_header\r\n"
            "1 0.5 2 3 255 4\r\n-1.25 0 2.5e-3 7 0 -3\r\n\r\n10 1 20 30 12 0\r\n3 0 1 2\r\n");
  StatusOr<LabeledCloud> cloud = ReadPly(path);
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  ASSERT_EQ(cloud->points.size(), 3u);
  EXPECT_EQ(cloud->points[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(cloud->points[1], Eigen::Vector3f(-1.25f, 2.5e-3f, 7));
  EXPECT_EQ(cloud->points[2], Eigen::Vector3f(10, 20, 30));
  EXPECT_EQ(cloud->labels, (std::vector<int32_t>{4, -3, 0}));
  std::filesystem::remove(path);
}

TEST(PlyTest, ReadsBinaryDoublesAfterAnotherElement) {
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement camera 2\nproperty list uchar float k\n"
      "element vertex 2\nproperty double x\nproperty double y\nproperty double z\n"
      "property uchar red\nproperty float nx\nproperty uint label\nend_header\n";
  for (uint8_t n : {2, 0}) {  // camera element: lists of 2 and 0 floats
    Append<uint8_t>(&bytes, n);
    for (int i = 0; i < n; ++i) Append<float>(&bytes, 9.f);
  }
  for (int i = 0; i < 2; ++i) {
    Append<double>(&bytes, 0.1 + i);
    Append<double>(&bytes, -2.0 * i);
    Append<double>(&bytes, 1e3);
    Append<uint8_t>(&bytes, 200);
    Append<float>(&bytes, 0.5f);
    Append<uint32_t>(&bytes, 40 + i);
  }
  StatusOr<LabeledCloud> cloud = ParsePly(bytes, "doubles.ply");
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  ASSERT_EQ(cloud->points.size(), 2u);
  EXPECT_EQ(cloud->points[1], Eigen::Vector3f(1.1f, -2.f, 1000.f));
  EXPECT_EQ(cloud->labels, (std::vector<int32_t>{40, 41}));
}

TEST(PlyTest, LabelOutsideInt32IsAnError) {
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
      "property float y\nproperty float z\nproperty uint label\nend_header\n";
  for (int k = 0; k < 3; ++k) Append<float>(&bytes, 1.f);
  Append<uint32_t>(&bytes, 4000000000u);
  StatusOr<LabeledCloud> cloud = ParsePly(bytes, "labels.ply");
  ASSERT_FALSE(cloud.ok());
  EXPECT_THAT(cloud.status().message(), HasSubstr("labels.ply: the label of vertex 0"));
}

TEST(PlyTest, TruncatedBinaryNamesFile) {
  std::string bytes = EncodePly(SomePoints());
  bytes.resize(bytes.size() - 5);
  StatusOr<LabeledCloud> cloud = ParsePly(bytes, "keyframes/3/cloud.ply");
  ASSERT_FALSE(cloud.ok());
  EXPECT_EQ(cloud.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(cloud.status().message(), HasSubstr("keyframes/3/cloud.ply"));
  EXPECT_THAT(cloud.status().message(), HasSubstr("truncated"));
}

TEST(PlyTest, TruncatedAsciiIsAnError) {
  StatusOr<LabeledCloud> cloud = ParsePly(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 2 3\n4 5 6\n",
      "a.ply");
  ASSERT_FALSE(cloud.ok());
  EXPECT_THAT(cloud.status().message(), HasSubstr("truncated"));
}

TEST(PlyTest, AsciiBadValueNamesLine) {
  StatusOr<LabeledCloud> cloud = ParsePly(
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 2 3\n4 five 6\n",
      "a.ply");
  ASSERT_FALSE(cloud.ok());
  EXPECT_THAT(cloud.status().message(), HasSubstr("a.ply:9: bad value 'five' for 'y'"));
}

TEST(PlyTest, RejectsMalformedHeaders) {
  struct Case {
    std::string bytes, expected;
  };
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  const Case cases[] = {
      {"PLY\n", "not a PLY file"},
      {"ply\nformat ascii 1.0\nelement vertex 1\n" + xyz, "no end_header"},
      {"ply\nformat binary_big_endian 1.0\nelement vertex 0\n" + xyz + "end_header\n",
       "unsupported format 'binary_big_endian'"},
      {"ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int v\nend_header\n",
       "no vertex element"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "end_header\n1 2\n",
       "lacks one of the properties x, y, z"},
      {"ply\nformat ascii 1.0\nelement vertex 1\n" + xyz + "property float label\nend_header\n",
       "'label' must be an integer type"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty int128 x\nend_header\n",
       "unknown property type 'int128'"},
      {"ply\nelement vertex 0\n" + xyz + "end_header\n", "no format line"},
  };
  for (const Case& c : cases) {
    StatusOr<LabeledCloud> cloud = ParsePly(c.bytes, "bad.ply");
    ASSERT_FALSE(cloud.ok()) << c.expected;
    EXPECT_EQ(cloud.status().code(), StatusCode::kInvalidArgument);
    EXPECT_THAT(cloud.status().message(), HasSubstr("bad.ply"));
    EXPECT_THAT(cloud.status().message(), HasSubstr(c.expected));
  }
}

TEST(PlyTest, HugeVertexCountIsRefusedWithoutAllocating) {
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  StatusOr<LabeledCloud> cloud = ParsePly(bytes, "huge.ply");
  ASSERT_FALSE(cloud.ok());
  EXPECT_THAT(cloud.status().message(), HasSubstr("truncated"));
}

// Header counts are checked against the bytes the file has before anything is reserved for
// them: 10^13 vertices in a small file is an error naming the file, the count and its size.
TEST(PlyTest, CountsBeyondTheFileAreRefusedBeforeReserving) {
  struct Case {
    std::string bytes, expected;
  };
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  const Case cases[] = {
      // Binary with a list: not a fixed stride, each vertex at least 12 + 1 bytes.
      {"ply\nformat binary_little_endian 1.0\nelement vertex 10000000000000\n" + xyz +
           "property list uchar int rings\nend_header\n" + std::string(26, '\0'),
       "declares 10000000000000 vertex entries of at least 13 bytes each"},
      // Ascii: each vertex needs a line.
      {"ply\nformat ascii 1.0\nelement vertex 10000000000000\n" + xyz + "end_header\n1 2 3\n",
       "declares 10000000000000 vertex entries of at least 2 bytes each"},
      // A skipped element before the vertices is checked too.
      {"ply\nformat ascii 1.0\nelement face 10000000000000\nproperty list uchar int v\n"
       "element vertex 1\n" + xyz + "end_header\n3 0 1 2\n1 2 3\n",
       "declares 10000000000000 face entries"},
  };
  for (const Case& c : cases) {
    StatusOr<LabeledCloud> cloud = ParsePly(c.bytes, "keyframes/3/cloud.ply");
    ASSERT_FALSE(cloud.ok()) << c.expected;
    EXPECT_EQ(cloud.status().code(), StatusCode::kInvalidArgument);
    EXPECT_THAT(cloud.status().message(), HasSubstr("keyframes/3/cloud.ply: truncated: "));
    EXPECT_THAT(cloud.status().message(), HasSubstr(c.expected));
    EXPECT_THAT(cloud.status().message(),
                HasSubstr("the file has " + std::to_string(c.bytes.size()) + " bytes"));
  }
}

TEST(PlyTest, ReadPlyNamesThePathOfAFileDeclaringTooManyVertices) {
  const auto path = TempPath("huge.ply");
  WriteText(path,
            "ply\nformat binary_little_endian 1.0\nelement vertex 10000000000000\n"
            "property float x\nproperty float y\nproperty float z\nproperty list uchar int r\n"
            "end_header\n");
  StatusOr<LabeledCloud> cloud = ReadPly(path);
  std::filesystem::remove(path);
  ASSERT_FALSE(cloud.ok());
  EXPECT_THAT(cloud.status().message(), HasSubstr(path.string() + ": truncated: the header declares "
                                                  "10000000000000 vertex entries"));
  EXPECT_THAT(cloud.status().message(), HasSubstr("0 remain for them"));
}

TEST(PlyTest, MissingFileNamesPath) {
  StatusOr<LabeledCloud> cloud = ReadPly("/nonexistent/dir/cloud.ply");
  ASSERT_FALSE(cloud.ok());
  EXPECT_THAT(cloud.status().message(), HasSubstr("/nonexistent/dir/cloud.ply"));
}

}  // namespace
}  // namespace exomap::core
