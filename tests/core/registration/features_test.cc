// SIFT extraction and the feature blob format.

#include "core/registration/features.h"

#include <gtest/gtest.h>

#include "tests/core/registration/synthetic_scene.h"

namespace exomap::core::registration {
namespace {

TEST(FeaturesTest, ExtractsUpToTheRequestedNumberOfFeatures) {
  const cv::Mat image = testing::RandomTexture(640, 1)(cv::Rect(0, 0, 640, 480));
  SiftOptions options;
  options.max_features = 500;
  auto f = ExtractSift(image, options);
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  EXPECT_GT(f->size(), 300u);
  EXPECT_LE(f->size(), 525u);  // OpenCV keeps ties at the cut
  EXPECT_EQ(f->descriptors.rows, static_cast<int>(f->size()));
  EXPECT_EQ(f->descriptors.cols, 128);
  EXPECT_EQ(f->image_width, 640);
  EXPECT_EQ(f->image_height, 480);
  for (const cv::KeyPoint& k : f->keypoints) {
    EXPECT_TRUE(k.pt.x >= 0 && k.pt.x < 640 && k.pt.y >= 0 && k.pt.y < 480);
  }
}

TEST(FeaturesTest, BlobRoundTripIsExact) {
  cv::Mat bgr;
  cv::cvtColor(testing::RandomTexture(512, 2), bgr, cv::COLOR_GRAY2BGR);
  auto f = ExtractSift(bgr);
  ASSERT_TRUE(f.ok()) << f.status().ToString();
  ASSERT_GT(f->size(), 100u);
  const std::string blob = SerializeFeatures(*f);
  EXPECT_EQ(blob.size(), 20 + 16 + f->size() * (24 + 128));
  auto back = DeserializeFeatures(blob);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), f->size());
  EXPECT_EQ(back->image_width, f->image_width);
  EXPECT_EQ(back->image_height, f->image_height);
  for (size_t i = 0; i < f->size(); ++i) {
    const cv::KeyPoint &a = f->keypoints[i], &b = back->keypoints[i];
    EXPECT_EQ(a.pt, b.pt);
    EXPECT_EQ(a.size, b.size);
    EXPECT_EQ(a.angle, b.angle);
    EXPECT_EQ(a.response, b.response);
    EXPECT_EQ(a.octave, b.octave);
  }
  // Quantising SIFT descriptors to bytes loses nothing.
  EXPECT_EQ(cv::norm(f->descriptors, back->descriptors, cv::NORM_INF), 0.0);
}

TEST(FeaturesTest, EmptyFeaturesRoundTrip) {
  ImageFeatures empty;
  empty.image_width = 10;
  auto back = DeserializeFeatures(SerializeFeatures(empty));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->size(), 0u);
  EXPECT_EQ(back->image_width, 10);
}

TEST(FeaturesTest, CorruptBlobsAreDataLoss) {
  auto f = ExtractSift(testing::RandomTexture(256, 3));
  ASSERT_TRUE(f.ok());
  const std::string blob = SerializeFeatures(*f);
  EXPECT_EQ(DeserializeFeatures(blob.substr(0, blob.size() - 1)).status().code(),
            StatusCode::kDataLoss);
  EXPECT_EQ(DeserializeFeatures("not a blob at all, just text").status().code(),
            StatusCode::kDataLoss);
  EXPECT_EQ(DeserializeFeatures("").status().code(), StatusCode::kDataLoss);
  std::string wrong_version = blob;
  wrong_version[4] = 9;
  EXPECT_EQ(DeserializeFeatures(wrong_version).status().code(), StatusCode::kDataLoss);
}

// The version-1 bytes earlier releases stored: "EXSF", version 1, then width, height,
// count, descriptor length and the keypoints, with no size and no CRC.
std::string VersionOneBlob(const ImageFeatures& f) {
  std::string out = "EXSF";
  auto u32 = [&out](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  auto f32 = [&out](float v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  u32(1);
  u32(f.image_width);
  u32(f.image_height);
  u32(static_cast<uint32_t>(f.size()));
  u32(128);
  for (size_t i = 0; i < f.size(); ++i) {
    const cv::KeyPoint& k = f.keypoints[i];
    f32(k.pt.x), f32(k.pt.y), f32(k.size), f32(k.angle), f32(k.response);
    u32(static_cast<uint32_t>(k.octave));
    for (int j = 0; j < 128; ++j) {
      out.push_back(static_cast<char>(cv::saturate_cast<uchar>(f.descriptors.at<float>(i, j))));
    }
  }
  return out;
}

TEST(FeaturesTest, BlobStoredByAnEarlierReleaseReadsTheSame) {
  auto f = ExtractSift(testing::RandomTexture(256, 4));
  ASSERT_TRUE(f.ok());
  ASSERT_GT(f->size(), 10u);
  auto old = DeserializeFeatures(VersionOneBlob(*f));
  ASSERT_TRUE(old.ok()) << old.status().ToString();
  auto now = DeserializeFeatures(SerializeFeatures(*f));
  ASSERT_TRUE(now.ok());
  EXPECT_EQ(SerializeFeatures(*old), SerializeFeatures(*now));
  EXPECT_EQ(old->image_width, f->image_width);
  EXPECT_EQ(cv::norm(f->descriptors, old->descriptors, cv::NORM_INF), 0.0);
  const std::string cut = VersionOneBlob(*f);
  EXPECT_EQ(DeserializeFeatures(cut.substr(0, cut.size() - 1)).status().code(),
            StatusCode::kDataLoss);
}

TEST(FeaturesTest, AFlippedByteIsDataLoss) {
  auto f = ExtractSift(testing::RandomTexture(256, 5));
  ASSERT_TRUE(f.ok());
  std::string blob = SerializeFeatures(*f);
  blob[blob.size() - 7] ^= 0x01;  // one descriptor byte: still parses, the CRC differs
  const Status status = DeserializeFeatures(blob).status();
  EXPECT_EQ(status.code(), StatusCode::kDataLoss);
  EXPECT_NE(status.message().find("SIFT feature blob: CRC mismatch"), std::string::npos)
      << status.message();
}

TEST(FeaturesTest, BadImagesAreInvalidArgument) {
  EXPECT_EQ(ExtractSift(cv::Mat()).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ExtractSift(cv::Mat(100, 100, CV_16U, cv::Scalar(5))).status().code(),
            StatusCode::kInvalidArgument);
  SiftOptions bad;
  bad.sigma = -1;
  EXPECT_EQ(ExtractSift(testing::RandomTexture(256, 4), bad).status().code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace exomap::core::registration
