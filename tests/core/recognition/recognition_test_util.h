#pragma once
// Shared helpers of the recognition tests: the real-data folder and synthetic images.

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "tests/missing_data.h"

namespace exomap::core::recognition::testing {

// The real-data folder (EXOMAP_DATA_DIR, see docs/benchmarks.md; absent in a fresh clone).
inline std::filesystem::path DataDir() {
  return exomap::testing::RealData();
}

// A 640x480 grey image of random filled shapes and noise: plenty of ORB corners, and a
// different picture for each seed.
inline cv::Mat TexturedImage(uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat img(480, 640, CV_8U, cv::Scalar(rng.uniform(60, 200)));
  for (int i = 0; i < 150; ++i) {
    const cv::Point p(rng.uniform(0, 640), rng.uniform(0, 480));
    const cv::Scalar colour(rng.uniform(0, 256));
    if (i % 2 == 0) {
      cv::rectangle(img, p, p + cv::Point(rng.uniform(8, 60), rng.uniform(8, 60)), colour,
                    cv::FILLED);
    } else {
      cv::circle(img, p, rng.uniform(4, 30), colour, cv::FILLED);
    }
  }
  cv::Mat noise(img.size(), CV_8U);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 20);
  img += noise;
  return img;
}

}  // namespace exomap::core::recognition::testing
