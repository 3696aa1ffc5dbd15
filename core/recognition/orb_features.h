#pragma once
// ORB keypoints and 32-byte descriptors of one keyframe image, and their compact
// binary serialisation (the server keeps it as a blob beside the keyframe).

#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/status.h"

namespace exomap::core::recognition {

// Parameters of cv::ORB; the defaults are those of ORB-SLAM-style place recognition.
struct OrbOptions {
  int num_features = 1000;
  float scale_factor = 1.2f;
  int num_levels = 8;
  int edge_threshold = 31;
  int fast_threshold = 20;

  // Returns true when the options are usable; otherwise fills *why.
  bool IsValid(std::string* why) const;
};

// Keypoints and their descriptors: descriptors is keypoints.size() x 32, CV_8U.
struct OrbFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

// Detects ORB features on an 8-bit grey or BGR image. An image with no texture gives
// an empty (0 x 32) result, not an error.
StatusOr<OrbFeatures> ExtractOrb(const cv::Mat& image, const OrbOptions& options = {});

// Decodes an encoded image (PNG, JPEG) as grey and detects ORB features on it.
StatusOr<OrbFeatures> ExtractOrbFromEncoded(std::string_view encoded,
                                            const OrbOptions& options = {});

// Serialises features to a little-endian blob behind the common blob header. Only the
// keypoints that have a 32-byte CV_8U descriptor row are kept (all, for ExtractOrb's output).
std::string SerializeOrbFeatures(const OrbFeatures& features);

// Parses a blob written by SerializeOrbFeatures (or an earlier release's version 1);
// DataLoss on corruption.
StatusOr<OrbFeatures> DeserializeOrbFeatures(std::string_view blob);

}  // namespace exomap::core::recognition
