// A textured box room rendered by ray casting; see synthetic_bundle.h.

#include "client/bundle/synthetic_bundle.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/common/uuid.h"

namespace exomap::client {
namespace {

constexpr double kRoom[3] = {6.0, 4.0, 2.5};  // box extent along x, y, z (metres)
constexpr double kTexelsPerMetre = 100;
constexpr double kMaxDepth = 8.0;  // metres; farther pixels get depth 0
constexpr double kStep = 0.3;      // metres between keyframes
constexpr double kBaseHeight = 1.0;
constexpr int kCloudStride = 4;              // every 4th pixel in u and v
constexpr int64_t kStartMs = 1797069600000;  // 2026-12-12T10:00:00Z

// Deterministic across standard libraries (unlike std::uniform_real_distribution).
double Uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng()) / 4294967296.0);
}

// One wall, the floor or the ceiling: the plane coordinate[axis] == offset, textured over the
// two other axes (u = the lower-numbered one).
struct Plane {
  int axis = 0;
  double offset = 0;
  int u_axis = 0, v_axis = 0;
  cv::Mat texture;  // CV_8UC3, kTexelsPerMetre texels per metre
};

cv::Scalar RandomColor(std::mt19937& rng) {
  return cv::Scalar(Uniform(rng, 0, 256), Uniform(rng, 0, 256), Uniform(rng, 0, 256));
}

// High-contrast random rectangles and blobs on a random background, plus mild noise.
cv::Mat MakeTexture(int width, int height, std::mt19937& rng) {
  cv::Mat tex(height, width, CV_8UC3, RandomColor(rng));
  const int shapes = width * height / 600;
  for (int i = 0; i < shapes; ++i) {
    cv::Point a(int(Uniform(rng, 0, width)), int(Uniform(rng, 0, height)));
    int size = int(Uniform(rng, 4, 40));
    if (rng() % 3 == 0) {
      cv::circle(tex, a, size / 2, RandomColor(rng), cv::FILLED);
    } else {
      cv::Point b(a.x + size, a.y + int(Uniform(rng, 4, 40)));
      cv::rectangle(tex, a, b, RandomColor(rng), cv::FILLED);
    }
  }
  for (int r = 0; r < height; ++r) {
    auto* row = tex.ptr<cv::Vec3b>(r);
    for (int c = 0; c < width; ++c) {
      int n = int(rng() % 21) - 10;
      for (int k = 0; k < 3; ++k) row[c][k] = cv::saturate_cast<uchar>(row[c][k] + n);
    }
  }
  return tex;
}

std::vector<Plane> MakeRoom(std::mt19937& rng) {
  std::vector<Plane> planes;
  for (int axis = 0; axis < 3; ++axis) {
    for (double offset : {0.0, kRoom[axis]}) {
      Plane p;
      p.axis = axis;
      p.offset = offset;
      p.u_axis = axis == 0 ? 1 : 0;
      p.v_axis = axis == 2 ? 1 : 2;
      p.texture = MakeTexture(int(kRoom[p.u_axis] * kTexelsPerMetre),
                              int(kRoom[p.v_axis] * kTexelsPerMetre), rng);
      planes.push_back(std::move(p));
    }
  }
  return planes;
}

struct Rendered {
  cv::Mat color;  // CV_8UC3
  cv::Mat depth;  // CV_16UC1, millimetres
};

// Casts one ray per pixel from the camera at T_m_c to the first wall it meets.
Rendered Render(const std::vector<Plane>& planes, const core::CameraCalibration& cam,
                const Eigen::Isometry3d& T_m_c) {
  Rendered out{cv::Mat(cam.height, cam.width, CV_8UC3), cv::Mat(cam.height, cam.width, CV_16UC1)};
  const Eigen::Matrix3d R = T_m_c.linear();
  const Eigen::Vector3d o = T_m_c.translation();
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      Eigen::Vector3d d = R * Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      double best = std::numeric_limits<double>::infinity();
      int hit = 0;
      for (int axis = 0; axis < 3; ++axis) {
        if (std::abs(d[axis]) < 1e-12) continue;
        int side = d[axis] > 0 ? 1 : 0;
        double t = (side * kRoom[axis] - o[axis]) / d[axis];
        if (t > 0 && t < best) best = t, hit = axis * 2 + side;
      }
      const Plane& p = planes[hit];
      Eigen::Vector3d x = o + best * d;
      int tu = std::clamp(int(x[p.u_axis] * kTexelsPerMetre), 0, p.texture.cols - 1);
      int tv = std::clamp(int(x[p.v_axis] * kTexelsPerMetre), 0, p.texture.rows - 1);
      out.color.at<cv::Vec3b>(v, u) = p.texture.at<cv::Vec3b>(tv, tu);
      double mm = std::round(best * cam.depth_scale);  // best is the optical-axis depth
      out.depth.at<uint16_t>(v, u) = best > kMaxDepth ? 0 : static_cast<uint16_t>(mm);
    }
  }
  return out;
}

std::string EncodePng(const cv::Mat& image) {
  std::vector<uchar> buffer;
  try {
    cv::imencode(".png", image, buffer);
  } catch (const std::exception&) {
    return "";  // ValidateSession reports the empty image
  }
  return std::string(buffer.begin(), buffer.end());
}

std::vector<Eigen::Vector3f> BackProject(const cv::Mat& depth, const core::CameraCalibration& cam) {
  std::vector<Eigen::Vector3f> cloud;
  const Eigen::Isometry3d T_b_c = cam.T_base_camera.ToIsometry();
  for (int v = 0; v < depth.rows; v += kCloudStride) {
    for (int u = 0; u < depth.cols; u += kCloudStride) {
      uint16_t raw = depth.at<uint16_t>(v, u);
      if (raw == 0) continue;
      double z = raw / cam.depth_scale;
      Eigen::Vector3d p_c(z * (u - cam.cx) / cam.fx, z * (v - cam.cy) / cam.fy, z);
      cloud.push_back((T_b_c * p_c).cast<float>());
    }
  }
  return cloud;
}

// The base moves along an ellipse around the room centre, starting at (3, 1) heading +x.
Eigen::Isometry3d TruePose(int i) {
  const double theta = -M_PI / 2 + i * kStep / 1.8;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() =
      Eigen::Vector3d(3 + 1.8 * std::cos(theta), 2 + 1.0 * std::sin(theta), kBaseHeight);
  const double yaw = std::atan2(1.0 * std::cos(theta), -1.8 * std::sin(theta));
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

std::string UuidFromSeed(uint32_t seed) {
  std::mt19937 rng(seed ^ 0x5eed1d5u);
  std::array<uint8_t, 16> b;
  for (uint8_t& x : b) x = static_cast<uint8_t>(rng() >> 24);
  return core::UuidFromBytes(b);
}

core::CameraCalibration MakeCamera(int width, int height) {
  core::CameraCalibration cam;
  cam.width = width;
  cam.height = height;
  cam.fx = cam.fy = 0.5 * width / std::tan(30.0 * M_PI / 180.0);  // 60 degree field of view
  cam.cx = 0.5 * width;
  cam.cy = 0.5 * height;
  cam.depth_scale = 1000.0;
  Eigen::Matrix3d R;  // optical frame (x right, y down, z forward) in the base frame
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  cam.T_base_camera.rotation = Eigen::Quaterniond(R).normalized();
  cam.T_base_camera.translation = Eigen::Vector3d(0.1, 0.0, 0.3);
  return cam;
}

core::Edge MakeEdge(int64_t from, int64_t to, const Eigen::Isometry3d& T, core::EdgeKind kind) {
  core::Edge e;
  e.from = from;
  e.to = to;
  e.T_from_to = core::Pose::FromIsometry(T);
  e.information = core::Matrix6d::Zero();
  e.information.diagonal() << 1e4, 1e4, 1e4, 1e3, 1e3, 1e3;
  e.kind = kind;
  return e;
}

}  // namespace

core::Session MakeSyntheticSession(const SyntheticSessionOptions& options) {
  const int n = std::max(1, options.keyframes);
  std::mt19937 rng(options.seed);
  core::Session session;
  core::SessionHeader& h = session.header;
  h.id = options.id.empty() ? UuidFromSeed(options.seed) : options.id;
  h.name = options.name;
  h.device = "synthetic-rgbd";
  h.started_at_ms = kStartMs;
  h.camera = MakeCamera(std::max(16, options.width), std::max(16, options.height));
  const std::vector<Plane> room = MakeRoom(rng);
  const Eigen::Isometry3d T_b_c = h.camera.T_base_camera.ToIsometry();

  Eigen::Isometry3d estimate = TruePose(0);
  for (int i = 0; i < n; ++i) {
    if (i > 0) {  // odometry: the true step with a little yaw and translation drift
      Eigen::Isometry3d step = TruePose(i - 1).inverse() * TruePose(i);
      step.translation() +=
          Eigen::Vector3d(Uniform(rng, -0.005, 0.005), Uniform(rng, -0.005, 0.005), 0);
      step.rotate(Eigen::AngleAxisd(Uniform(rng, -0.005, 0.005), Eigen::Vector3d::UnitZ()));
      estimate = estimate * step;
    }
    core::Vertex v;
    v.id = i;
    v.timestamp = kStartMs / 1000.0 + i;
    v.T_m_b = core::Pose::FromIsometry(estimate);
    v.label = i < (n + 1) / 2 ? "corridor" : "office";
    h.vertices.push_back(v);

    Rendered image = Render(room, h.camera, TruePose(i) * T_b_c);
    core::Keyframe k;
    k.vertex_id = i;
    k.color_png = EncodePng(image.color);
    k.depth_png = EncodePng(image.depth);
    k.cloud = BackProject(image.depth, h.camera);
    session.keyframes.push_back(std::move(k));
  }
  for (int i = 0; i + 1 < n; ++i) {
    h.edges.push_back(MakeEdge(
        i, i + 1, h.vertices[i].T_m_b.ToIsometry().inverse() * h.vertices[i + 1].T_m_b.ToIsometry(),
        core::EdgeKind::kOdometry));
  }
  if (n >= 4) {  // the loop closure measures the true relative pose
    h.edges.push_back(
        MakeEdge(0, n - 1, TruePose(0).inverse() * TruePose(n - 1), core::EdgeKind::kLoop));
  }
  return session;
}

}  // namespace exomap::client
