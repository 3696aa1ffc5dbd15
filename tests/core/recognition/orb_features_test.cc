#include "core/recognition/orb_features.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "core/common/blob_header.h"

#include "tests/core/recognition/recognition_test_util.h"

namespace exomap::core::recognition {
namespace {

using testing::TexturedImage;

TEST(OrbFeaturesTest, TexturedImageGivesDescriptorPerKeypoint) {
  StatusOr<OrbFeatures> f = ExtractOrb(TexturedImage(1));
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  EXPECT_GT(f->keypoints.size(), 300u);
  EXPECT_LE(f->keypoints.size(), 1000u);
  EXPECT_EQ(f->descriptors.rows, static_cast<int>(f->keypoints.size()));
  EXPECT_EQ(f->descriptors.cols, 32);
  EXPECT_EQ(f->descriptors.type(), CV_8U);
}

TEST(OrbFeaturesTest, FeatureBudgetIsHonoured) {
  OrbOptions options;
  options.num_features = 200;
  StatusOr<OrbFeatures> f = ExtractOrb(TexturedImage(2), options);
  ASSERT_TRUE(f.ok());
  EXPECT_LE(f->keypoints.size(), 200u);
  EXPECT_GT(f->keypoints.size(), 100u);
}

TEST(OrbFeaturesTest, BlankImageIsEmptyNotAnError) {
  StatusOr<OrbFeatures> f = ExtractOrb(cv::Mat(480, 640, CV_8U, cv::Scalar(128)));
  ASSERT_TRUE(f.ok());
  EXPECT_TRUE(f->keypoints.empty());
  EXPECT_EQ(f->descriptors.rows, 0);
}

TEST(OrbFeaturesTest, BadInputIsRejected) {
  EXPECT_EQ(ExtractOrb(cv::Mat()).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ExtractOrb(cv::Mat(10, 10, CV_32F)).status().code(), StatusCode::kInvalidArgument);
  OrbOptions bad;
  bad.scale_factor = 1.0f;
  EXPECT_EQ(ExtractOrb(TexturedImage(1), bad).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ExtractOrbFromEncoded("not an image").status().code(), StatusCode::kInvalidArgument);
}

TEST(OrbFeaturesTest, ColourAndEncodedImagesGiveTheSameFeatures) {
  const cv::Mat grey = TexturedImage(3);
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  std::vector<uchar> png;
  ASSERT_TRUE(cv::imencode(".png", bgr, png));
  StatusOr<OrbFeatures> a = ExtractOrb(grey);
  StatusOr<OrbFeatures> b = ExtractOrb(bgr);
  StatusOr<OrbFeatures> c =
      ExtractOrbFromEncoded(std::string_view(reinterpret_cast<char*>(png.data()), png.size()));
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(cv::norm(a->descriptors, b->descriptors, cv::NORM_HAMMING), 0);
  EXPECT_EQ(cv::norm(a->descriptors, c->descriptors, cv::NORM_HAMMING), 0);
}

TEST(OrbFeaturesTest, SerialisationRoundTrips) {
  StatusOr<OrbFeatures> f = ExtractOrb(TexturedImage(4));
  ASSERT_TRUE(f.ok());
  const std::string blob = SerializeOrbFeatures(*f);
  EXPECT_LT(blob.size(), f->keypoints.size() * 60 + 64);  // compact: 24 + 32 bytes each
  StatusOr<OrbFeatures> g = DeserializeOrbFeatures(blob);
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  ASSERT_EQ(g->keypoints.size(), f->keypoints.size());
  for (size_t i = 0; i < f->keypoints.size(); ++i) {
    EXPECT_EQ(g->keypoints[i].pt, f->keypoints[i].pt);
    EXPECT_EQ(g->keypoints[i].angle, f->keypoints[i].angle);
    EXPECT_EQ(g->keypoints[i].size, f->keypoints[i].size);
    EXPECT_EQ(g->keypoints[i].response, f->keypoints[i].response);
    EXPECT_EQ(g->keypoints[i].octave, f->keypoints[i].octave);
  }
  EXPECT_EQ(cv::norm(f->descriptors, g->descriptors, cv::NORM_HAMMING), 0);
}

TEST(OrbFeaturesTest, CorruptOrTruncatedBlobIsDataLoss) {
  StatusOr<OrbFeatures> f = ExtractOrb(TexturedImage(5));
  ASSERT_TRUE(f.ok());
  std::string blob = SerializeOrbFeatures(*f);
  std::string flipped = blob;
  flipped[blob.size() / 2] ^= 0x10;
  EXPECT_EQ(DeserializeOrbFeatures(flipped).status().code(), StatusCode::kDataLoss);
  EXPECT_EQ(DeserializeOrbFeatures(blob.substr(0, blob.size() - 7)).status().code(),
            StatusCode::kDataLoss);
  EXPECT_EQ(DeserializeOrbFeatures("").status().code(), StatusCode::kDataLoss);
}

// The version-1 bytes earlier releases stored: "EXOF", version 1 and the descriptor length
// as uint16, the count, the keypoints (x, y, size, angle, response, octave), the descriptors,
// then a CRC-32 of all of that.
std::string VersionOneBlob(const OrbFeatures& f) {
  std::string out = "EXOF";
  auto put = [&out](const auto& x) { out.append(reinterpret_cast<const char*>(&x), sizeof(x)); };
  put(uint16_t{1});
  put(uint16_t{32});
  put(static_cast<uint32_t>(f.keypoints.size()));
  for (const cv::KeyPoint& k : f.keypoints) {
    put(k.pt.x), put(k.pt.y), put(k.size), put(k.angle), put(k.response);
    put(static_cast<int32_t>(k.octave));
  }
  out.append(reinterpret_cast<const char*>(f.descriptors.data), f.descriptors.total());
  put(Crc32(out));
  return out;
}

TEST(OrbFeaturesTest, BlobStoredByAnEarlierReleaseReadsTheSame) {
  StatusOr<OrbFeatures> f = ExtractOrb(TexturedImage(6));
  ASSERT_TRUE(f.ok());
  ASSERT_FALSE(f->keypoints.empty());
  const std::string old = VersionOneBlob(*f);
  StatusOr<OrbFeatures> g = DeserializeOrbFeatures(old);
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_EQ(SerializeOrbFeatures(*g), SerializeOrbFeatures(*f));
  EXPECT_EQ(cv::norm(f->descriptors, g->descriptors, cv::NORM_HAMMING), 0);
  std::string flipped = old;
  flipped[old.size() / 2] ^= 0x10;
  EXPECT_EQ(DeserializeOrbFeatures(flipped).status().code(), StatusCode::kDataLoss);
}

TEST(OrbFeaturesTest, AFlippedByteNamesTheCrcMismatch) {
  StatusOr<OrbFeatures> f = ExtractOrb(TexturedImage(5));
  ASSERT_TRUE(f.ok());
  std::string blob = SerializeOrbFeatures(*f);
  blob[blob.size() - 3] ^= 0x01;  // a descriptor bit
  const Status status = DeserializeOrbFeatures(blob).status();
  EXPECT_EQ(status.code(), StatusCode::kDataLoss);
  EXPECT_NE(status.message().find("ORB feature blob: CRC mismatch"), std::string::npos)
      << status.message();
}

TEST(OrbFeaturesTest, EmptyFeaturesRoundTrip) {
  StatusOr<OrbFeatures> g = DeserializeOrbFeatures(SerializeOrbFeatures(OrbFeatures{}));
  ASSERT_TRUE(g.ok());
  EXPECT_TRUE(g->keypoints.empty());
  EXPECT_EQ(g->descriptors.rows, 0);
}

}  // namespace
}  // namespace exomap::core::recognition
