#include "core/session/session_validation.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <exception>
#include <opencv2/imgcodecs.hpp>
#include <unordered_map>
#include <unordered_set>

namespace exomap::core {
namespace {

constexpr double kQuaternionNormTolerance = 1e-3;
constexpr double kSymmetryTolerance = 1e-6;  // relative to the largest entry

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

Status Invalid(const std::string& what, const std::string& problem) {
  return InvalidArgument(what + ": " + problem);
}

Status CheckPose(const Pose& pose, const std::string& what) {
  if (!pose.translation.allFinite()) return Invalid(what, "translation is not finite");
  if (!pose.rotation.coeffs().allFinite()) return Invalid(what, "quaternion is not finite");
  double norm = pose.rotation.norm();
  if (std::abs(norm - 1.0) > kQuaternionNormTolerance) {
    return Invalid(what, "quaternion norm " + Num(norm) + " is not 1");
  }
  return Status::Ok();
}

Status CheckCalibration(const CameraCalibration& c, const UploadLimits& limits) {
  const std::string what = "camera";
  if (c.width <= 0 || c.height <= 0) {
    return Invalid(what, "image size " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                             " must be positive");
  }
  if (c.width > limits.max_image_width || c.height > limits.max_image_height) {
    return ResourceExhausted(what + ": image size " + std::to_string(c.width) + "x" +
                             std::to_string(c.height) + " exceeds the limit " +
                             std::to_string(limits.max_image_width) + "x" +
                             std::to_string(limits.max_image_height));
  }
  if (!(std::isfinite(c.fx) && c.fx > 0) || !(std::isfinite(c.fy) && c.fy > 0)) {
    return Invalid(what, "focal lengths fx " + Num(c.fx) + ", fy " + Num(c.fy) +
                             " must be finite and positive");
  }
  if (!std::isfinite(c.cx) || !std::isfinite(c.cy)) {
    return Invalid(what, "principal point cx, cy must be finite");
  }
  if (!(std::isfinite(c.depth_scale) && c.depth_scale > 0)) {
    return Invalid(what, "depth_scale " + Num(c.depth_scale) + " must be finite and positive");
  }
  if (!(std::isfinite(c.stereo_baseline) && c.stereo_baseline >= 0)) {
    return Invalid(
        what, "stereo_baseline " + Num(c.stereo_baseline) + " must be finite and not negative");
  }
  return CheckPose(c.T_base_camera, "camera T_base_camera");
}

}  // namespace

Status ValidateVertex(const Vertex& v) {
  const std::string what = "vertex " + std::to_string(v.id);
  if (!std::isfinite(v.timestamp)) return Invalid(what, "timestamp is not finite");
  EXOMAP_RETURN_IF_ERROR(CheckPose(v.T_m_b, what));
  if (!IsValidPlaceLabel(v.label)) {
    return Invalid(what, "label '" + v.label + "' must be at most " +
                             std::to_string(kMaxLabelLength) +
                             " characters of [a-z0-9_-] (lower case)");
  }
  return Status::Ok();
}

namespace {

Status CheckInformation(const Matrix6d& info, const std::string& what) {
  if (!info.allFinite()) return Invalid(what, "information matrix is not finite");
  const double scale = info.cwiseAbs().maxCoeff();
  for (int r = 0; r < 6; ++r) {
    for (int c = r + 1; c < 6; ++c) {
      if (std::abs(info(r, c) - info(c, r)) > kSymmetryTolerance * scale) {
        return Invalid(what, "information matrix is not symmetric (entry " + std::to_string(r) +
                                 "," + std::to_string(c) + " is " + Num(info(r, c)) + ", entry " +
                                 std::to_string(c) + "," + std::to_string(r) + " is " +
                                 Num(info(c, r)) + ")");
      }
    }
  }
  Eigen::LLT<Matrix6d> llt(0.5 * (info + info.transpose()));
  if (scale == 0 || llt.info() != Eigen::Success) {
    return Invalid(what, "information matrix is not positive definite");
  }
  return Status::Ok();
}

}  // namespace

Status ValidateEdge(const Edge& e, const std::unordered_set<int64_t>& ids) {
  const std::string what = "edge " + std::to_string(e.from) + " -> " + std::to_string(e.to);
  if (!ids.count(e.from)) return Invalid(what, "unknown vertex " + std::to_string(e.from));
  if (!ids.count(e.to)) return Invalid(what, "unknown vertex " + std::to_string(e.to));
  if (e.from == e.to) return Invalid(what, "an edge must join two different vertices");
  int kind = static_cast<int>(e.kind);
  if (kind < static_cast<int>(EdgeKind::kOdometry) ||
      kind > static_cast<int>(EdgeKind::kInterSession)) {
    return Invalid(what, "unknown edge kind " + std::to_string(kind));
  }
  EXOMAP_RETURN_IF_ERROR(CheckPose(e.T_from_to, what));
  return CheckInformation(e.information, what);
}

namespace {

// The fields of a PNG's IHDR chunk.
struct PngInfo {
  uint32_t width = 0;
  uint32_t height = 0;
  int bit_depth = 0;
  int color_type = 0;  // 0 grey, 2 RGB, 3 palette, 4 grey+alpha, 6 RGBA
};

uint32_t BigEndian32(const std::string& b, size_t at) {
  return (uint32_t(uint8_t(b[at])) << 24) | (uint32_t(uint8_t(b[at + 1])) << 16) |
         (uint32_t(uint8_t(b[at + 2])) << 8) | uint32_t(uint8_t(b[at + 3]));
}

// Reads the IHDR chunk without decoding anything.
StatusOr<PngInfo> ReadPngInfo(const std::string& png, const std::string& what) {
  static const char kSignature[8] = {'\x89', 'P', 'N', 'G', '\r', '\n', '\x1a', '\n'};
  if (png.empty()) return Invalid(what, "is empty");
  if (png.size() < 33 || png.compare(0, 8, kSignature, 8) != 0) {
    return Invalid(what, "is not a PNG file (bad signature)");
  }
  if (BigEndian32(png, 8) != 13 || png.compare(12, 4, "IHDR") != 0) {
    return Invalid(what, "is not a valid PNG (no IHDR chunk first)");
  }
  PngInfo info;
  info.width = BigEndian32(png, 16);
  info.height = BigEndian32(png, 20);
  info.bit_depth = uint8_t(png[24]);
  info.color_type = uint8_t(png[25]);
  return info;
}

const char* ColorTypeName(int t) {
  switch (t) {
    case 0:
      return "grey";
    case 2:
      return "RGB";
    case 3:
      return "palette";
    case 4:
      return "grey+alpha";
    case 6:
      return "RGBA";
  }
  return "unknown colour type";
}

Status CheckPngSize(const PngInfo& info, const CameraCalibration& camera,
                    const UploadLimits& limits, const std::string& what) {
  std::string size = std::to_string(info.width) + "x" + std::to_string(info.height);
  if (info.width > uint32_t(limits.max_image_width) ||
      info.height > uint32_t(limits.max_image_height)) {
    return ResourceExhausted(what + ": image size " + size + " exceeds the limit " +
                             std::to_string(limits.max_image_width) + "x" +
                             std::to_string(limits.max_image_height));
  }
  if (info.width != uint32_t(camera.width) || info.height != uint32_t(camera.height)) {
    return Invalid(what, "image size " + size + " does not match the calibration " +
                             std::to_string(camera.width) + "x" + std::to_string(camera.height));
  }
  return Status::Ok();
}

// Decodes the PNG to confirm it is whole; OpenCV errors become a status.
Status CheckPngDecodes(const std::string& png, int expected_depth, const std::string& what) {
  cv::Mat image;
  try {
    cv::Mat buffer(1, static_cast<int>(png.size()), CV_8UC1, const_cast<char*>(png.data()));
    image = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const std::exception& e) {
    return Invalid(what, std::string("is not a valid PNG (") + e.what() + ")");
  }
  if (image.empty()) return Invalid(what, "is not a valid PNG (decoding failed)");
  if (image.depth() != expected_depth) return Invalid(what, "decodes to an unexpected bit depth");
  return Status::Ok();
}

// Checks an 8-bit grey/RGB/RGBA image of the calibration's size.
Status CheckColorPng(const std::string& png, const CameraCalibration& camera,
                     const UploadLimits& limits, const std::string& what) {
  StatusOr<PngInfo> info = ReadPngInfo(png, what);
  if (!info.ok()) return info.status();
  EXOMAP_RETURN_IF_ERROR(CheckPngSize(*info, camera, limits, what));
  bool colour_ok = info->color_type == 0 || info->color_type == 2 || info->color_type == 6;
  if (info->bit_depth != 8 || !colour_ok) {
    return Invalid(what, "is " + std::to_string(info->bit_depth) + "-bit " +
                             ColorTypeName(info->color_type) + ", must be 8-bit grey, RGB or RGBA");
  }
  return CheckPngDecodes(png, CV_8U, what);
}

Status CheckDepthPng(const std::string& png, const CameraCalibration& camera,
                     const UploadLimits& limits, const std::string& what) {
  StatusOr<PngInfo> info = ReadPngInfo(png, what);
  if (!info.ok()) return info.status();
  EXOMAP_RETURN_IF_ERROR(CheckPngSize(*info, camera, limits, what));
  if (info->bit_depth != 16 || info->color_type != 0) {
    return Invalid(what, "is " + std::to_string(info->bit_depth) + "-bit " +
                             ColorTypeName(info->color_type) + ", must be 16-bit single channel");
  }
  return CheckPngDecodes(png, CV_16U, what);
}

}  // namespace

bool IsUuid(const std::string& id) {
  if (id.size() != 36) return false;
  for (size_t i = 0; i < id.size(); ++i) {
    bool dash = i == 8 || i == 13 || i == 18 || i == 23;
    if (dash ? id[i] != '-' : !std::isxdigit(static_cast<unsigned char>(id[i]))) return false;
  }
  return true;
}

bool IsValidPlaceLabel(const std::string& label) {
  if (label.size() > kMaxLabelLength) return false;
  for (char c : label) {
    bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

Status ValidateSessionMetadata(const SessionHeader& header, const UploadLimits& limits) {
  if (!IsUuid(header.id)) {
    return Invalid("session id '" + header.id + "'",
                   "must be a UUID (8-4-4-4-12 hexadecimal digits)");
  }
  if (header.name.size() > kMaxNameLength || header.device.size() > kMaxNameLength) {
    return InvalidArgument("session name and device must be at most " +
                           std::to_string(kMaxNameLength) + " bytes");
  }
  return CheckCalibration(header.camera, limits);
}

Status ValidateSessionHeader(const SessionHeader& header, const UploadLimits& limits) {
  EXOMAP_RETURN_IF_ERROR(ValidateSessionMetadata(header, limits));
  if (header.vertices.empty()) return InvalidArgument("the session has no vertices");
  if (static_cast<int64_t>(header.vertices.size()) > limits.max_vertices) {
    return ResourceExhausted(std::to_string(header.vertices.size()) +
                             " vertices exceed the limit of " +
                             std::to_string(limits.max_vertices));
  }
  if (static_cast<int64_t>(header.edges.size()) > limits.max_edges) {
    return ResourceExhausted(std::to_string(header.edges.size()) + " edges exceed the limit of " +
                             std::to_string(limits.max_edges));
  }
  std::unordered_set<int64_t> ids;
  for (const Vertex& v : header.vertices) {
    if (!ids.insert(v.id).second) {
      return Invalid("vertex " + std::to_string(v.id), "duplicate vertex id");
    }
    EXOMAP_RETURN_IF_ERROR(ValidateVertex(v));
  }
  for (const Edge& e : header.edges) EXOMAP_RETURN_IF_ERROR(ValidateEdge(e, ids));
  return ValidateWalkPlausibility(header, limits);
}

namespace {

std::string Metres(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f m", m);
  return buf;
}

Status CheckExtentAndPath(const SessionHeader& header, const UploadLimits& limits) {
  std::vector<const Vertex*> by_time;
  for (const Vertex& v : header.vertices) by_time.push_back(&v);
  std::stable_sort(by_time.begin(), by_time.end(),
                   [](const Vertex* a, const Vertex* b) { return a->timestamp < b->timestamp; });
  Eigen::Vector3d lo = by_time.front()->T_m_b.translation, hi = lo;
  double path = 0;
  for (size_t i = 0; i < by_time.size(); ++i) {
    const Eigen::Vector3d& p = by_time[i]->T_m_b.translation;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    if (i > 0) path += (p - by_time[i - 1]->T_m_b.translation).norm();
  }
  const double extent = (hi - lo).maxCoeff();
  if (extent > limits.max_extent_m) {
    return InvalidArgument("the session's vertices span " + Metres(extent) +
                           ", more than upload_limits.max_extent_m (" +
                           Metres(limits.max_extent_m) + "): check the poses in graph.g2o");
  }
  if (path > limits.max_path_length_m) {
    return InvalidArgument("the session's path is " + Metres(path) +
                           " long, more than upload_limits.max_path_length_m (" +
                           Metres(limits.max_path_length_m) + ")");
  }
  return Status::Ok();
}

Status CheckEdgeLengths(const SessionHeader& header, const UploadLimits& limits) {
  std::unordered_map<int64_t, double> time_of;
  for (const Vertex& v : header.vertices) time_of[v.id] = v.timestamp;
  for (const Edge& e : header.edges) {
    const std::string what = "edge " + std::to_string(e.from) + " -> " + std::to_string(e.to);
    const double length = e.T_from_to.translation.norm();
    if (length > limits.max_extent_m) {
      return Invalid(what, "is " + Metres(length) +
                               " long, more than upload_limits.max_extent_m (" +
                               Metres(limits.max_extent_m) + ")");
    }
    if (e.kind != EdgeKind::kOdometry) continue;
    const double seconds = std::abs(time_of.at(e.to) - time_of.at(e.from));
    const double allowed = limits.max_speed_mps * seconds + kEdgeLengthSlackM;
    if (length > allowed) {
      return Invalid(what, "moves " + Metres(length) + " in " + Num(seconds) +
                               " s, faster than upload_limits.max_speed_mps (" +
                               Num(limits.max_speed_mps) + " m/s) allows");
    }
  }
  return Status::Ok();
}

}  // namespace

Status ValidateWalkPlausibility(const SessionHeader& header, const UploadLimits& limits) {
  if (header.vertices.empty()) return Status::Ok();
  EXOMAP_RETURN_IF_ERROR(CheckExtentAndPath(header, limits));
  return CheckEdgeLengths(header, limits);
}

Status ValidateKeyframe(const Keyframe& keyframe, const CameraCalibration& camera,
                        const UploadLimits& limits) {
  const std::string what = "keyframe " + std::to_string(keyframe.vertex_id) + ": ";
  EXOMAP_RETURN_IF_ERROR(CheckColorPng(keyframe.color_png, camera, limits, what + "color.png"));
  EXOMAP_RETURN_IF_ERROR(CheckDepthPng(keyframe.depth_png, camera, limits, what + "depth.png"));
  if (!keyframe.right_png.empty()) {
    if (!(camera.stereo_baseline > 0)) {
      return InvalidArgument(what + "right.png is present but the camera's stereo_baseline " +
                             "is 0; set it (metres) or drop the right image");
    }
    EXOMAP_RETURN_IF_ERROR(CheckColorPng(keyframe.right_png, camera, limits, what + "right.png"));
  }
  if (static_cast<int64_t>(keyframe.cloud.size()) > limits.max_cloud_points) {
    return ResourceExhausted(what + "cloud has " + std::to_string(keyframe.cloud.size()) +
                             " points, more than the limit of " +
                             std::to_string(limits.max_cloud_points));
  }
  for (size_t i = 0; i < keyframe.cloud.size(); ++i) {
    if (!keyframe.cloud[i].allFinite()) {
      return InvalidArgument(what + "cloud point " + std::to_string(i) + " is not finite");
    }
  }
  return Status::Ok();
}

Status ValidateCalibration(const CameraCalibration& camera, const UploadLimits& limits) {
  return CheckCalibration(camera, limits);
}

Status ValidateQueryImageHeaders(const std::string& color_png, const std::string& depth_png,
                                 const std::string& right_png, const CameraCalibration& camera,
                                 const UploadLimits& limits, const std::string& what) {
  auto check = [&](const std::string& png, int bit_depth, bool colour, const std::string& name) {
    StatusOr<PngInfo> info = ReadPngInfo(png, what + ": " + name);
    if (!info.ok()) return info.status();
    EXOMAP_RETURN_IF_ERROR(CheckPngSize(*info, camera, limits, what + ": " + name));
    const bool type_ok =
        colour ? (info->color_type == 0 || info->color_type == 2 || info->color_type == 6)
               : info->color_type == 0;
    if (info->bit_depth != bit_depth || !type_ok) {
      return Invalid(what + ": " + name,
                     "is " + std::to_string(info->bit_depth) + "-bit " +
                         ColorTypeName(info->color_type) + ", must be " +
                         (colour ? "8-bit grey, RGB or RGBA" : "16-bit single channel"));
    }
    return Status::Ok();
  };
  EXOMAP_RETURN_IF_ERROR(check(color_png, 8, true, "colour image"));
  if (!depth_png.empty()) EXOMAP_RETURN_IF_ERROR(check(depth_png, 16, false, "depth image"));
  if (!right_png.empty()) EXOMAP_RETURN_IF_ERROR(check(right_png, 8, true, "right image"));
  return Status::Ok();
}

Status ValidateSession(const Session& session, const UploadLimits& limits) {
  EXOMAP_RETURN_IF_ERROR(ValidateSessionHeader(session.header, limits));
  std::unordered_map<int64_t, int> keyframes_of;
  for (const Vertex& v : session.header.vertices) keyframes_of[v.id] = 0;
  for (const Keyframe& k : session.keyframes) {
    auto it = keyframes_of.find(k.vertex_id);
    const std::string what = "keyframe " + std::to_string(k.vertex_id);
    if (it == keyframes_of.end()) return Invalid(what, "there is no such vertex");
    if (++it->second > 1) {
      return Invalid(what, "duplicate keyframe for vertex " + std::to_string(k.vertex_id));
    }
  }
  for (const Vertex& v : session.header.vertices) {
    if (keyframes_of[v.id] == 0) return Invalid("vertex " + std::to_string(v.id), "no keyframe");
  }
  for (const Keyframe& k : session.keyframes) {
    EXOMAP_RETURN_IF_ERROR(ValidateKeyframe(k, session.header.camera, limits));
  }
  return Status::Ok();
}

}  // namespace exomap::core
