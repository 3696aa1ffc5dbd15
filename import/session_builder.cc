#include "import/session_builder.h"

#include <Eigen/Cholesky>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <tuple>

#include "core/common/uuid.h"
#include "core/session/session_validation.h"
#include "import/keyframe_selection.h"
#include "import/labels.h"

namespace exomap::import {
namespace {

constexpr double kDepthScale = 1000.0;  // depth.png in millimetres
constexpr size_t kFloorPointsPerKeyframe = 1500;
constexpr size_t kMaxFloorPoints = 300000;
constexpr float kFloorSampleRange = 3.0f;  // metres from the base

core::StatusOr<std::string> EncodePng(const cv::Mat& image, const std::string& what) {
  std::vector<uchar> buffer;
  try {
    if (!cv::imencode(".png", image, buffer)) return core::Internal(what + ": PNG encoding failed");
  } catch (const cv::Exception& e) {
    return core::Internal(what + ": PNG encoding failed: " + e.what());
  }
  return std::string(buffer.begin(), buffer.end());
}

cv::Mat DepthToMillimetres(const cv::Mat& depth_m) {
  cv::Mat out(depth_m.size(), CV_16UC1);
  for (int v = 0; v < depth_m.rows; ++v) {
    for (int u = 0; u < depth_m.cols; ++u) {
      const float z = depth_m.at<float>(v, u);
      const double mm = std::round(z * kDepthScale);
      out.at<uint16_t>(v, u) = std::isfinite(z) && mm > 0 && mm <= 65535 ? uint16_t(mm) : 0;
    }
  }
  return out;
}

}  // namespace

std::vector<Eigen::Vector3f> CloudFromDepth(const cv::Mat& depth_m,
                                            const core::CameraCalibration& camera,
                                            const CloudOptions& options) {
  const Eigen::Isometry3d T_b_c = camera.T_base_camera.ToIsometry();
  const int stride = std::max(1, options.stride);
  std::map<std::tuple<int64_t, int64_t, int64_t>, std::pair<Eigen::Vector3d, int>> voxels;
  for (int v = 0; v < depth_m.rows; v += stride) {
    for (int u = 0; u < depth_m.cols; u += stride) {
      const double z = depth_m.at<float>(v, u);
      if (!(z >= options.min_depth && z <= options.max_depth)) continue;
      const Eigen::Vector3d p = T_b_c * Eigen::Vector3d(z * (u - camera.cx) / camera.fx,
                                                        z * (v - camera.cy) / camera.fy, z);
      const double s = options.voxel_size > 0 ? options.voxel_size : 1e-6;
      auto key = std::make_tuple(int64_t(std::floor(p.x() / s)), int64_t(std::floor(p.y() / s)),
                                 int64_t(std::floor(p.z() / s)));
      auto& [sum, n] = voxels[key];
      if (n == 0) sum.setZero();
      sum += p;
      ++n;
    }
  }
  std::vector<Eigen::Vector3f> cloud;
  cloud.reserve(voxels.size());
  for (const auto& [key, acc] : voxels) cloud.push_back((acc.first / acc.second).cast<float>());
  return cloud;
}

core::Matrix6d StepInformation(const Eigen::Isometry3d& T_m_from, const Eigen::Isometry3d& T_m_to,
                               const std::optional<core::Matrix6d>& cov_from,
                               const std::optional<core::Matrix6d>& cov_to,
                               const OdometryNoise& noise, bool* from_covariance) {
  *from_covariance = false;
  if (cov_from && cov_to) {
    // The step's covariance as the growth of the absolute one, expressed in the from frame.
    core::Matrix6d R = core::Matrix6d::Zero();
    R.topLeftCorner<3, 3>() = T_m_from.rotation().transpose();
    R.bottomRightCorner<3, 3>() = T_m_from.rotation().transpose();
    core::Matrix6d step = R * (*cov_to - *cov_from) * R.transpose();
    step = 0.5 * (step + step.transpose());
    Eigen::LLT<core::Matrix6d> llt(step);
    if (llt.info() == Eigen::Success && step.allFinite()) {
      core::Matrix6d info = step.inverse();
      info = 0.5 * (info + info.transpose());
      if (info.allFinite() && Eigen::LLT<core::Matrix6d>(info).info() == Eigen::Success) {
        *from_covariance = true;
        return info;
      }
    }
  }
  const Eigen::Isometry3d step = T_m_from.inverse() * T_m_to;
  const double st =
      std::max(noise.min_translation_sd, noise.translation_fraction * step.translation().norm());
  const double sr =
      std::max(noise.min_rotation_sd_deg, noise.rotation_fraction * RotationDeg(step)) * M_PI /
      180.0;
  core::Matrix6d info = core::Matrix6d::Zero();
  info.diagonal() << 1 / (st * st), 1 / (st * st), 1 / (st * st), 1 / (sr * sr), 1 / (sr * sr),
      1 / (sr * sr);
  return info;
}

std::string UuidFromText(const std::string& text) {
  uint64_t h1 = 1469598103934665603ull, h2 = 1099511628211ull ^ 0x9e3779b97f4a7c15ull;
  for (unsigned char c : text) {
    h1 = (h1 ^ c) * 1099511628211ull;
    h2 = (h2 ^ c) * 0x100000001b3ull + (h2 >> 29);
  }
  std::array<uint8_t, 16> b;
  for (int i = 0; i < 8; ++i) b[i] = uint8_t(h1 >> (8 * i)), b[8 + i] = uint8_t(h2 >> (8 * i));
  return core::UuidFromBytes(b);
}

SessionBuilder::SessionBuilder(const ImportOptions& options, const core::CameraCalibration& camera,
                               std::string device, std::string id_text)
    : options_(options) {
  core::SessionHeader& h = session_.header;
  // The options that change the bundle are part of the id: another selection of keyframes
  // is another session, not a conflicting upload of the same one.
  char opts[256];
  std::snprintf(opts, sizeof(opts), "|kf %g %g %g|cloud %d %g %g %g|gravity %d %g|%s",
                options.keyframes.distance, options.keyframes.rotation_deg,
                options.keyframes.interval, options.cloud.stride, options.cloud.min_depth,
                options.cloud.max_depth, options.cloud.voxel_size, int(options.gravity.align),
                options.gravity.max_tilt_deg, options.labels_csv.c_str());
  h.id = UuidFromText(id_text + opts + options.name);
  h.name = options.name;
  h.device = std::move(device);
  h.camera = camera;
  h.camera.depth_scale = kDepthScale;
}

core::Status SessionBuilder::Add(const KeyframeInput& in) {
  core::SessionHeader& h = session_.header;
  const std::string what = "keyframe at t=" + std::to_string(in.timestamp);
  if (!h.vertices.empty() && in.timestamp <= h.vertices.back().timestamp) {
    return core::InvalidArgument(what + ": keyframes out of time order");
  }
  if (in.color.cols != h.camera.width || in.color.rows != h.camera.height ||
      in.depth.size() != in.color.size() || in.depth.type() != CV_32F) {
    return core::InvalidArgument(
        what + ": colour " + std::to_string(in.color.cols) + "x" + std::to_string(in.color.rows) +
        " / depth " + std::to_string(in.depth.cols) + "x" + std::to_string(in.depth.rows) +
        " do not match the camera's " + std::to_string(h.camera.width) + "x" +
        std::to_string(h.camera.height));
  }
  core::Vertex v;
  v.id = static_cast<int64_t>(h.vertices.size());
  v.timestamp = in.timestamp;
  v.T_m_b = core::Pose::FromIsometry(in.T_m_b);
  core::Keyframe k;
  k.vertex_id = v.id;
  auto color = EncodePng(in.color, what + " colour");
  if (!color.ok()) return color.status();
  auto depth = EncodePng(DepthToMillimetres(in.depth), what + " depth");
  if (!depth.ok()) return depth.status();
  k.color_png = std::move(*color);
  k.depth_png = std::move(*depth);
  if (!in.right.empty()) {
    auto right = EncodePng(in.right, what + " right");
    if (!right.ok()) return right.status();
    k.right_png = std::move(*right);
  }
  k.cloud = CloudFromDepth(in.depth, h.camera, options_.cloud);
  // The floor sample keeps near points only: depth error grows with distance (stereo: with
  // its square), and a far floor tilts the fitted plane.
  std::vector<Eigen::Vector3f> near;
  for (const Eigen::Vector3f& p : k.cloud) {
    if (p.norm() <= kFloorSampleRange) near.push_back(p);
  }
  const size_t step = std::max<size_t>(1, near.size() / kFloorPointsPerKeyframe);
  for (size_t i = 0; i < near.size() && floor_sample_.size() < kMaxFloorPoints; i += step) {
    floor_sample_.push_back(in.T_m_b * near[i].cast<double>());
  }
  EXOMAP_RETURN_IF_ERROR(core::ValidateKeyframe(k, h.camera));
  if (options_.keyframe_sink) {
    EXOMAP_RETURN_IF_ERROR(options_.keyframe_sink(k));
  } else {
    session_.keyframes.push_back(std::move(k));
  }
  h.vertices.push_back(v);
  covariances_.push_back(in.pose_covariance);
  return core::Status::Ok();
}

core::Status SessionBuilder::CheckGravity() {
  core::SessionHeader& h = session_.header;
  std::optional<UpEstimate> up = UpFromImu(imu_);
  if (!up) {
    std::vector<Eigen::Vector3d> bases;
    for (const core::Vertex& v : h.vertices) bases.push_back(v.T_m_b.translation);
    // The cameras' mean "up" (minus the image y axis) says roughly where the floor is.
    Eigen::Vector3d prior = Eigen::Vector3d::Zero();
    const Eigen::Quaterniond R_b_c = h.camera.T_base_camera.rotation;
    for (const core::Vertex& v : h.vertices)
      prior -= v.T_m_b.rotation * (R_b_c * Eigen::Vector3d::UnitY());
    up = UpFromFloor(floor_sample_, bases, prior.norm() > 1e-6 ? prior : Eigen::Vector3d::UnitZ());
  }
  if (!up) {
    Log("gravity: no IMU and no floor plane found; the session frame's tilt is not checked");
    return core::Status::Ok();
  }
  char tilt[32];
  std::snprintf(tilt, sizeof(tilt), "%.1f", up->TiltDeg());
  if (up->TiltDeg() <= options_.gravity.max_tilt_deg && !options_.gravity.align) {
    Log(std::string("gravity: the session frame is tilted ") + tilt + " deg (from the " +
        up->source + "), within " + std::to_string(options_.gravity.max_tilt_deg).substr(0, 4) +
        " deg");
    return core::Status::Ok();
  }
  if (!options_.gravity.align) {
    return core::FailedPrecondition(
        std::string("the session frame is tilted ") + tilt + " deg against gravity (from the " +
        up->source + "); the merged terrain would slope. Pass --align-gravity to rotate the " +
        "session frame to gravity, or raise --max-tilt");
  }
  const Eigen::Quaterniond R = Eigen::Quaterniond::FromTwoVectors(up->up, Eigen::Vector3d::UnitZ());
  for (core::Vertex& v : h.vertices) {
    v.T_m_b.translation = R * v.T_m_b.translation;
    v.T_m_b.rotation = (R * v.T_m_b.rotation).normalized();
  }
  Log(std::string("gravity: rotated the session frame by ") + tilt + " deg to gravity (from the " +
      up->source + ")");
  return core::Status::Ok();
}

core::StatusOr<core::Session> SessionBuilder::Finish() {
  core::SessionHeader& h = session_.header;
  if (h.vertices.empty()) {
    return core::InvalidArgument(
        "no keyframe: the source has no frame with a pose and depth "
        "in the chosen range");
  }
  if (!options_.labels_csv.empty()) {
    auto ranges = ReadLabelRanges(options_.labels_csv);
    if (!ranges.ok()) return ranges.status();
    for (core::Vertex& v : h.vertices) v.label = LabelAt(*ranges, v.timestamp);
  }
  int with_covariance = 0;
  for (size_t i = 0; i + 1 < h.vertices.size(); ++i) {
    const Eigen::Isometry3d a = h.vertices[i].T_m_b.ToIsometry();
    const Eigen::Isometry3d b = h.vertices[i + 1].T_m_b.ToIsometry();
    core::Edge e;
    e.from = h.vertices[i].id;
    e.to = h.vertices[i + 1].id;
    e.T_from_to = core::Pose::FromIsometry(a.inverse() * b);
    bool used = false;
    e.information =
        StepInformation(a, b, covariances_[i], covariances_[i + 1], options_.noise, &used);
    with_covariance += used;
    e.kind = core::EdgeKind::kOdometry;
    h.edges.push_back(e);
  }
  if (!h.edges.empty()) {
    Log("odometry: " + std::to_string(with_covariance) + " of " + std::to_string(h.edges.size()) +
        " edges weighted from the source's covariance, the rest by the default noise model");
  }
  EXOMAP_RETURN_IF_ERROR(CheckGravity());
  if (h.vertices.front().timestamp > 0) {
    h.started_at_ms = std::llround(h.vertices.front().timestamp * 1000.0);
  }
  EXOMAP_RETURN_IF_ERROR(core::ValidateSessionHeader(h));
  return std::move(session_);
}

}  // namespace exomap::import
