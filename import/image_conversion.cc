#include "import/image_conversion.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>

namespace exomap::import {
namespace {

// Wraps the message's rows (honouring step) as a Mat of `type`, copied.
core::StatusOr<cv::Mat> Wrap(const RosImage& image, int type, const std::string& what) {
  const size_t row_bytes = size_t{image.width} * CV_ELEM_SIZE(type);
  if (image.width == 0 || image.height == 0) return core::InvalidArgument(what + ": empty image");
  if (image.step < row_bytes) {
    return core::InvalidArgument(what + ": step " + std::to_string(image.step) + " is less than " +
                                 std::to_string(row_bytes) + " bytes per row of " + image.encoding);
  }
  cv::Mat view(int(image.height), int(image.width), type, const_cast<char*>(image.data.data()),
               image.step);
  cv::Mat copy = view.clone();
  const bool host_big = std::endian::native == std::endian::big;
  const int elem = CV_ELEM_SIZE1(type);
  if (elem > 1 && image.is_bigendian != host_big) {
    uint8_t* p = copy.ptr<uint8_t>();
    for (size_t i = 0; i + elem <= copy.total() * copy.elemSize(); i += elem) {
      std::reverse(p + i, p + i + elem);
    }
  }
  return copy;
}

}  // namespace

core::StatusOr<cv::Mat> ColorImage(const RosImage& image) {
  const std::string& e = image.encoding;
  const std::string what =
      "image " + std::to_string(image.width) + "x" + std::to_string(image.height) + " " + e;
  if (e == "mono8" || e == "8UC1") return Wrap(image, CV_8UC1, what);
  if (e == "bgr8" || e == "8UC3") return Wrap(image, CV_8UC3, what);
  if (e == "mono16") {  // e.g. an infrared stream: keep the high byte
    auto raw = Wrap(image, CV_16UC1, what);
    if (!raw.ok()) return raw.status();
    cv::Mat grey;
    raw->convertTo(grey, CV_8U, 1.0 / 256.0);
    return grey;
  }
  if (e != "rgb8" && e != "rgba8" && e != "bgra8") {
    return core::InvalidArgument(what + ": unsupported colour encoding '" + e +
                                 "' (mono8, mono16, rgb8, bgr8, rgba8, bgra8)");
  }
  auto m = Wrap(image, e == "rgb8" ? CV_8UC3 : CV_8UC4, what);
  if (!m.ok()) return m.status();
  cv::Mat bgr;
  cv::cvtColor(*m, bgr,
               e == "rgb8"    ? cv::COLOR_RGB2BGR
               : e == "rgba8" ? cv::COLOR_RGBA2BGR
                              : cv::COLOR_BGRA2BGR);
  return bgr;
}

core::StatusOr<cv::Mat> DepthImage(const RosImage& image) {
  const std::string& e = image.encoding;
  const std::string what =
      "depth image " + std::to_string(image.width) + "x" + std::to_string(image.height) + " " + e;
  cv::Mat metres;
  if (e == "16UC1" || e == "mono16") {
    auto raw = Wrap(image, CV_16UC1, what);
    if (!raw.ok()) return raw.status();
    raw->convertTo(metres, CV_32F, 0.001);
  } else if (e == "32FC1") {
    auto raw = Wrap(image, CV_32FC1, what);
    if (!raw.ok()) return raw.status();
    metres = *raw;
    for (float& z : cv::Mat_<float>(metres)) {
      if (!std::isfinite(z) || z < 0) z = 0;
    }
  } else {
    return core::InvalidArgument(what + ": unsupported depth encoding '" + e +
                                 "' (16UC1 or mono16 in millimetres, 32FC1 in metres)");
  }
  return metres;
}

}  // namespace exomap::import
