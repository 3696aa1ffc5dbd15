#pragma once
// SIFT features of one keyframe image, computed once at upload and kept as a blob.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/common/status.h"

namespace exomap::core::registration {

// Options of SIFT extraction (cv::SIFT).
struct SiftOptions {
  int max_features = 1500;           // strongest keypoints kept; 0 = all
  int octave_layers = 3;             // layers per octave (Lowe's default)
  double contrast_threshold = 0.04;  // lower finds more, weaker keypoints
  double edge_threshold = 10.0;      // higher keeps more edge-like keypoints
  double sigma = 1.6;                // blur of the first octave
  // OpenCV 4.6 always doubles the image before its first octave (Lowe's octave -1), which
  // is three quarters of SIFT's time. false starts at the image's own resolution instead:
  // the image is halved, extracted (OpenCV doubles it back) and the keypoints scaled to the
  // full image. About 4x faster, with about half the keypoints and none of the finest scale;
  // for queries matched against full-scale map features, not for the map's own.
  bool upsample_first_octave = true;

  // Returns true when the options are usable; otherwise fills *error.
  bool IsValid(std::string* error) const;
};

// Keypoints and their descriptors, row i of `descriptors` belongs to keypoints[i].
// Keypoint coordinates are pixels of the image they were extracted from; registration
// treats them as pinhole (undistorted) pixels, so extract from undistorted or rectified images.
struct ImageFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;  // N x 128, CV_32F, SIFT values (integers in 0..255)
  int image_width = 0;
  int image_height = 0;

  size_t size() const { return keypoints.size(); }
};

// Extracts SIFT features from an 8-bit grey or BGR image. Fails on an empty or
// non-8-bit image, never throws.
StatusOr<ImageFeatures> ExtractSift(const cv::Mat& image, const SiftOptions& options = {});

// Encodes features as compact little-endian bytes: the common blob header (core/common/
// blob_header.h: "EXSF", version 2, size, CRC-32), image size, keypoint count and descriptor
// length (16 bytes), then per keypoint 24 bytes of geometry and the 128-value descriptor as
// uint8 (lossless for SIFT, whose descriptor values are integers in 0..255).
std::string SerializeFeatures(const ImageFeatures& features);

// Decodes bytes written by SerializeFeatures (or an earlier release's version 1); DataLoss on
// truncated, corrupt or foreign bytes.
StatusOr<ImageFeatures> DeserializeFeatures(const std::string& bytes);

}  // namespace exomap::core::registration
