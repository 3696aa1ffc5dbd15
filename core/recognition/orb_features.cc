#include "core/recognition/orb_features.h"

#include <algorithm>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/blob_header.h"
#include "core/recognition/binary_descriptor.h"
#include "core/recognition/byte_io.h"

namespace exomap::core::recognition {
namespace {

// Version 2: a blob header, then the descriptor length (uint16), the keypoint count, the
// keypoints and the descriptors. Version 1 (earlier releases): "EXOF", version 1 as a uint16,
// the same body and a CRC-32 trailer over all of it; still read.
constexpr BlobFormat kOrbBlob{"ORB feature blob", "EXOF", 2};
constexpr uint16_t kTrailerVersion = 1;
constexpr size_t kTrailerHeaderBytes = 6;  // magic and uint16 version before a version-1 body
constexpr uint32_t kMaxSerializedKeypoints = 1u << 20;

// One keypoint as stored: position, scale, orientation, response, pyramid level.
struct StoredKeypoint {
  float x, y, size, angle, response;
  int32_t octave;
};
static_assert(sizeof(StoredKeypoint) == 24);

}  // namespace

bool OrbOptions::IsValid(std::string* why) const {
  if (num_features < 1) {
    *why = "ORB num_features must be at least 1";
  } else if (!(scale_factor > 1.0f)) {
    *why = "ORB scale_factor must be greater than 1";
  } else if (num_levels < 1) {
    *why = "ORB num_levels must be at least 1";
  } else if (edge_threshold < 0 || fast_threshold < 0) {
    *why = "ORB thresholds must not be negative";
  } else {
    return true;
  }
  return false;
}

StatusOr<OrbFeatures> ExtractOrb(const cv::Mat& image, const OrbOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return InvalidArgument(why);
  if (image.empty()) return InvalidArgument("ORB extraction got an empty image");
  if (image.depth() != CV_8U ||
      (image.channels() != 1 && image.channels() != 3 && image.channels() != 4)) {
    return InvalidArgument("ORB extraction needs an 8-bit grey, BGR or BGRA image");
  }
  try {
    cv::Mat grey = image;
    if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    if (image.channels() == 4) cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
    cv::Ptr<cv::ORB> orb = cv::ORB::create(options.num_features, options.scale_factor,
                                           options.num_levels, options.edge_threshold, 0, 2,
                                           cv::ORB::HARRIS_SCORE, 31, options.fast_threshold);
    OrbFeatures out;
    orb->detectAndCompute(grey, cv::noArray(), out.keypoints, out.descriptors);
    if (out.descriptors.empty()) {
      out.keypoints.clear();
      out.descriptors = cv::Mat(0, kDescriptorBytes, CV_8U);
    }
    return out;
  } catch (const cv::Exception& e) {
    return InvalidArgument(std::string("ORB extraction failed in OpenCV: ") + e.what());
  }
}

StatusOr<OrbFeatures> ExtractOrbFromEncoded(std::string_view encoded, const OrbOptions& options) {
  if (encoded.empty()) return InvalidArgument("ORB extraction got an empty encoded image");
  cv::Mat image;
  try {
    const cv::Mat buffer(1, static_cast<int>(encoded.size()), CV_8U,
                         const_cast<char*>(encoded.data()));
    image = cv::imdecode(buffer, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    return InvalidArgument(std::string("could not decode the keyframe image: ") + e.what());
  }
  if (image.empty()) {
    return InvalidArgument("could not decode the keyframe image (not a PNG/JPEG?)");
  }
  return ExtractOrb(image, options);
}

std::string SerializeOrbFeatures(const OrbFeatures& features) {
  std::string out;
  const cv::Mat& d = features.descriptors;
  const bool usable = d.type() == CV_8U && d.cols == kDescriptorBytes;
  const uint32_t n = usable ? static_cast<uint32_t>(std::min<size_t>(features.keypoints.size(),
                                                                     static_cast<size_t>(d.rows)))
                            : 0;
  out.reserve(6 + n * (sizeof(StoredKeypoint) + kDescriptorBytes));
  ByteWriter w(&out);
  w.Put(static_cast<uint16_t>(kDescriptorBytes));
  w.Put(n);
  for (uint32_t i = 0; i < n; ++i) {
    const cv::KeyPoint& kp = features.keypoints[i];
    w.Put(StoredKeypoint{kp.pt.x, kp.pt.y, kp.size, kp.angle, kp.response, kp.octave});
  }
  for (uint32_t i = 0; i < n; ++i) {
    w.PutBytes(d.ptr<uint8_t>(static_cast<int>(i)), kDescriptorBytes);
  }
  return WrapBlob(kOrbBlob, out);
}

namespace {

// The body of a version-1 or version-2 ORB blob, checked against its CRC.
StatusOr<std::string_view> OrbBody(std::string_view blob) {
  uint16_t old_version = 0;
  if (blob.size() >= kTrailerHeaderBytes && blob.substr(0, 4) == kOrbBlob.magic &&
      BlobVersion(kOrbBlob, blob) != kOrbBlob.version) {
    std::memcpy(&old_version, blob.data() + 4, sizeof(old_version));
  }
  if (old_version != kTrailerVersion) return UnwrapBlob(kOrbBlob, blob);
  std::string_view payload;
  if (!CheckCrcTrailer(blob, &payload)) return DataLoss("ORB feature blob: CRC mismatch (version 1)");
  return payload.substr(kTrailerHeaderBytes);
}

}  // namespace

StatusOr<OrbFeatures> DeserializeOrbFeatures(std::string_view blob) {
  StatusOr<std::string_view> body = OrbBody(blob);
  if (!body.ok()) return body.status();
  ByteReader r(*body);
  uint16_t bytes = 0;
  uint32_t n = 0;
  if (!r.Get(&bytes) || bytes != kDescriptorBytes || !r.Get(&n) || n > kMaxSerializedKeypoints ||
      r.remaining() != static_cast<size_t>(n) * (sizeof(StoredKeypoint) + kDescriptorBytes)) {
    return DataLoss("ORB feature blob has an inconsistent size");
  }
  OrbFeatures out;
  out.keypoints.reserve(n);
  for (uint32_t i = 0; i < n; ++i) {
    StoredKeypoint s;
    r.Get(&s);
    out.keypoints.emplace_back(cv::Point2f(s.x, s.y), s.size, s.angle, s.response, s.octave);
  }
  out.descriptors = cv::Mat(static_cast<int>(n), kDescriptorBytes, CV_8U);
  if (n > 0) r.GetBytes(out.descriptors.data, static_cast<size_t>(n) * kDescriptorBytes);
  return out;
}

}  // namespace exomap::core::recognition
