#include "core/registration/features.h"

#include <cmath>
#include <cstring>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/blob_header.h"

namespace exomap::core::registration {
namespace {

// Version 2: a blob header, then the body. Version 1 (earlier releases): "EXSF", version 1,
// then the same body, without size or CRC; still read.
constexpr BlobFormat kFeatureBlob{"SIFT feature blob", "EXSF", 2};
constexpr uint32_t kHeaderlessVersion = 1;
constexpr int kDescriptorLength = 128;
constexpr size_t kBodyHeaderBytes = 16;  // width, height, count, descriptor length
constexpr size_t kKeypointBytes = 24 + kDescriptorLength;

void PutU32(uint32_t v, std::string* out) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

void PutF32(float f, std::string* out) {
  uint32_t v;
  std::memcpy(&v, &f, 4);
  PutU32(v, out);
}

uint32_t GetU32(const char* p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<uint32_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return v;
}

float GetF32(const char* p) {
  uint32_t v = GetU32(p);
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}

// Moves keypoints found in a cv::pyrDown'd image to the full image: pyrDown's pixel i is the
// Gaussian-weighted mean centred on the full image's pixel 2i.
void ScaleToFullImage(std::vector<cv::KeyPoint>* keypoints) {
  for (cv::KeyPoint& k : *keypoints) {
    k.pt *= 2.0f;
    k.size *= 2.0f;
  }
}

}  // namespace

bool SiftOptions::IsValid(std::string* error) const {
  if (max_features < 0) {
    *error = "max_features must be >= 0";
  } else if (octave_layers < 1) {
    *error = "octave_layers must be >= 1";
  } else if (!(contrast_threshold > 0) || !(edge_threshold > 0) || !(sigma > 0)) {
    *error = "contrast_threshold, edge_threshold and sigma must be > 0";
  } else {
    return true;
  }
  return false;
}

StatusOr<ImageFeatures> ExtractSift(const cv::Mat& image, const SiftOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgument("SIFT options: " + error);
  if (image.empty()) return InvalidArgument("SIFT extraction: the image is empty");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    return InvalidArgument("SIFT extraction: expected an 8-bit grey or BGR image");
  }
  ImageFeatures features;
  features.image_width = image.cols;
  features.image_height = image.rows;
  try {
    cv::Mat grey = image;
    if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    cv::Ptr<cv::SIFT> sift =
        cv::SIFT::create(options.max_features, options.octave_layers, options.contrast_threshold,
                         options.edge_threshold, options.sigma);
    if (options.upsample_first_octave) {
      sift->detectAndCompute(grey, cv::noArray(), features.keypoints, features.descriptors);
    } else {
      cv::Mat half;
      cv::pyrDown(grey, half);
      sift->detectAndCompute(half, cv::noArray(), features.keypoints, features.descriptors);
      ScaleToFullImage(&features.keypoints);
    }
  } catch (const cv::Exception& e) {
    return Internal(std::string("SIFT extraction failed in OpenCV: ") + e.what());
  }
  if (features.descriptors.empty()) {
    features.descriptors = cv::Mat(0, kDescriptorLength, CV_32F);
  }
  return features;
}

std::string SerializeFeatures(const ImageFeatures& features) {
  std::string out;
  out.reserve(kBodyHeaderBytes + features.size() * kKeypointBytes);
  PutU32(static_cast<uint32_t>(features.image_width), &out);
  PutU32(static_cast<uint32_t>(features.image_height), &out);
  PutU32(static_cast<uint32_t>(features.size()), &out);
  PutU32(kDescriptorLength, &out);
  for (size_t i = 0; i < features.size(); ++i) {
    const cv::KeyPoint& k = features.keypoints[i];
    PutF32(k.pt.x, &out);
    PutF32(k.pt.y, &out);
    PutF32(k.size, &out);
    PutF32(k.angle, &out);
    PutF32(k.response, &out);
    PutU32(static_cast<uint32_t>(k.octave), &out);
    const float* d = features.descriptors.ptr<float>(static_cast<int>(i));
    for (int j = 0; j < kDescriptorLength; ++j) {
      out.push_back(static_cast<char>(cv::saturate_cast<uchar>(d[j])));
    }
  }
  return WrapBlob(kFeatureBlob, out);
}

StatusOr<ImageFeatures> DeserializeFeatures(const std::string& bytes) {
  StatusOr<std::string_view> checked =
      BlobBody(kFeatureBlob, bytes, kHeaderlessVersion, HeaderlessLayout::kNoChecksum);
  if (!checked.ok()) return checked.status();
  const std::string_view body = *checked;
  if (body.size() < kBodyHeaderBytes) return DataLoss("SIFT feature blob: truncated header");
  const char* p = body.data();
  if (GetU32(p + 12) != kDescriptorLength) {
    return DataLoss("SIFT feature blob: descriptor length is not 128");
  }
  const size_t count = GetU32(p + 8);
  if (body.size() != kBodyHeaderBytes + count * kKeypointBytes) {
    return DataLoss("SIFT feature blob: size " + std::to_string(body.size()) +
                    " does not match " + std::to_string(count) + " keypoints (truncated?)");
  }
  ImageFeatures features;
  features.image_width = static_cast<int>(GetU32(p));
  features.image_height = static_cast<int>(GetU32(p + 4));
  features.keypoints.resize(count);
  features.descriptors = cv::Mat(static_cast<int>(count), kDescriptorLength, CV_32F);
  p += kBodyHeaderBytes;
  for (size_t i = 0; i < count; ++i, p += kKeypointBytes) {
    cv::KeyPoint& k = features.keypoints[i];
    k.pt = {GetF32(p), GetF32(p + 4)};
    k.size = GetF32(p + 8);
    k.angle = GetF32(p + 12);
    k.response = GetF32(p + 16);
    k.octave = static_cast<int>(GetU32(p + 20));
    float* d = features.descriptors.ptr<float>(static_cast<int>(i));
    for (int j = 0; j < kDescriptorLength; ++j) d[j] = static_cast<unsigned char>(p[24 + j]);
  }
  return features;
}

}  // namespace exomap::core::registration
