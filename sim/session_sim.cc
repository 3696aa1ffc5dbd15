#include "sim/session_sim.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <tuple>

namespace exomap::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
using Vector6d = Eigen::Matrix<double, 6, 1>;

uint64_t Mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

uint64_t HashString(const std::string& s, uint64_t salt) {
  uint64_t h = 1469598103934665603ull ^ salt;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return Mix(h);
}

// A small rigid motion from (tx, ty, tz, rx, ry, rz).
Eigen::Isometry3d Delta(const Vector6d& e) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = e.head<3>();
  const Eigen::Vector3d r = e.tail<3>();
  if (r.norm() > 0) T.linear() = Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
  return T;
}

core::Matrix6d Information(const Vector6d& sigma) {
  core::Matrix6d info = core::Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) info(i, i) = 1.0 / (sigma[i] * sigma[i]);
  return info;
}

double HeadingDiff(const core::Pose& a, const core::Pose& b) {
  return std::abs(std::remainder(Heading(a) - Heading(b), 2 * M_PI));
}

// Voxel-grid centroids of the back-projected depth, in the base frame, in key order.
std::vector<Eigen::Vector3f> Submap(const cv::Mat& depth, const core::CameraCalibration& cam,
                                    const Eigen::Isometry3d& T_bc, double voxel, int step) {
  std::map<std::tuple<int, int, int>, std::pair<Eigen::Vector3d, int>> cells;
  for (int y = 0; y < depth.rows; y += step) {
    const float* row = depth.ptr<float>(y);
    for (int x = 0; x < depth.cols; x += step) {
      const double z = row[x];
      if (z <= 0) continue;
      const Eigen::Vector3d p =
          T_bc * Eigen::Vector3d((x - cam.cx) * z / cam.fx, (y - cam.cy) * z / cam.fy, z);
      const auto key = std::make_tuple(static_cast<int>(std::floor(p.x() / voxel)),
                                       static_cast<int>(std::floor(p.y() / voxel)),
                                       static_cast<int>(std::floor(p.z() / voxel)));
      auto [it, fresh] = cells.try_emplace(key, Eigen::Vector3d::Zero(), 0);
      it->second.first += p;
      it->second.second += 1;
    }
  }
  std::vector<Eigen::Vector3f> out;
  out.reserve(cells.size());
  for (const auto& [key, c] : cells) out.push_back((c.first / c.second).cast<float>());
  return out;
}

std::string EncodePng(const cv::Mat& img) {
  std::vector<uchar> buf;
  cv::imencode(".png", img, buf, {cv::IMWRITE_PNG_COMPRESSION, 6});
  return std::string(buf.begin(), buf.end());
}

cv::Mat DepthToU16(const cv::Mat& depth, double scale) {
  cv::Mat out(depth.size(), CV_16U);
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const double v = std::round(depth.at<float>(y, x) * scale);
      out.at<uint16_t>(y, x) = static_cast<uint16_t>(std::clamp(v, 0.0, 65535.0));
    }
  }
  return out;
}

// Drifting odometry: the noisy relative motions between consecutive vertices.
std::vector<core::Edge> OdometryEdges(const Trajectory& gt, const OdometryNoiseOptions& o,
                                      std::mt19937_64* rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Vector3d bias_t(o.translation_drift * n01(*rng), o.translation_drift * n01(*rng),
                         0.25 * o.translation_drift * n01(*rng));
  double bias_yaw = o.yaw_drift * n01(*rng);
  std::vector<core::Edge> edges;
  for (size_t k = 1; k < gt.size(); ++k) {
    const Eigen::Isometry3d rel = gt[k - 1].pose.ToIsometry().inverse() * gt[k].pose.ToIsometry();
    const double d = rel.translation().norm();
    Vector6d err, sigma;
    for (int i = 0; i < 3; ++i) {
      err[i] = bias_t[i] * d + o.translation_white * n01(*rng);
      sigma[i] = std::hypot(std::max(o.translation_drift * (i == 2 ? 0.25 : 1.0), 1e-4) * d,
                            o.translation_white);
      err[3 + i] = o.rotation_white * n01(*rng);
      sigma[3 + i] = o.rotation_white;
    }
    err[5] += bias_yaw * d;
    sigma[5] = std::hypot(o.yaw_drift * d, o.rotation_white);
    const double walk = o.bias_walk * std::sqrt(d);
    bias_t += Eigen::Vector3d(walk * n01(*rng), walk * n01(*rng), 0.25 * walk * n01(*rng));
    bias_yaw += 0.1 * walk * n01(*rng);
    core::Edge e;
    e.from = static_cast<int64_t>(k - 1);
    e.to = static_cast<int64_t>(k);
    e.T_from_to = core::Pose::FromIsometry(rel * Delta(err));
    e.information = Information(sigma);
    e.kind = core::EdgeKind::kOdometry;
    edges.push_back(e);
  }
  return edges;
}

// Loop edges where the walk revisits a place; a `wrong_fraction` of them join j to a
// far-away vertex with the measurement of the true pair (perceptual aliasing).
std::vector<core::Edge> LoopEdges(const Trajectory& gt, const LoopOptions& o, std::mt19937_64* rng,
                                  int* wrong) {
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<core::Edge> edges;
  int last_j = -1000000;
  for (size_t j = 0; j < gt.size(); ++j) {
    if (static_cast<int>(j) - last_j < o.min_vertex_gap) continue;
    int best = -1;
    double best_d = o.max_distance;
    for (size_t i = 0; i < j; ++i) {
      if (gt[j].t - gt[i].t < o.min_time_gap) break;
      const double d = (gt[j].pose.translation - gt[i].pose.translation).head<2>().norm();
      if (d < best_d && HeadingDiff(gt[i].pose, gt[j].pose) < o.max_yaw_deg * kDeg) {
        best_d = d;
        best = static_cast<int>(i);
      }
    }
    if (best < 0) continue;
    last_j = static_cast<int>(j);
    const Eigen::Isometry3d rel = gt[best].pose.ToIsometry().inverse() * gt[j].pose.ToIsometry();
    Vector6d err, sigma;
    for (int i = 0; i < 3; ++i) {
      sigma[i] = o.translation_sigma;
      sigma[3 + i] = o.rotation_sigma_deg * kDeg;
    }
    for (int i = 0; i < 6; ++i) err[i] = sigma[i] * n01(*rng);
    int from = best;
    if (u01(*rng) < o.wrong_fraction) {
      // The wrong place: the vertex farthest from j among a few random draws.
      std::uniform_int_distribution<int> pick(0, static_cast<int>(j) - 1);
      double far = 0;
      for (int k = 0; k < 8; ++k) {
        const int c = pick(*rng);
        const double d = (gt[c].pose.translation - gt[j].pose.translation).norm();
        if (d > far) {
          far = d;
          from = c;
        }
      }
      if (far > 3.0)
        ++*wrong;
      else
        from = best;
    }
    core::Edge e;
    e.from = from;
    e.to = static_cast<int64_t>(j);
    e.T_from_to = core::Pose::FromIsometry(rel * Delta(err));
    e.information = Information(sigma);
    e.kind = core::EdgeKind::kLoop;
    edges.push_back(e);
  }
  return edges;
}

}  // namespace

core::CameraCalibration DefaultThighCamera(int width, int height) {
  core::CameraCalibration c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 525.0 * width / 640.0;
  c.cx = (width - 1) / 2.0;
  c.cy = (height - 1) / 2.0;
  c.depth_scale = 1000.0;
  Eigen::Matrix3d optical;  // columns: camera x, y, z axes in the base frame
  optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(5.0 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix() * optical;
  T.translation() = Eigen::Vector3d(0.08, 0.10, -0.20);
  c.T_base_camera = core::Pose::FromIsometry(T);
  return c;
}

std::string DeterministicUuid(const std::string& key) {
  const uint64_t a = HashString(key, 1), b = HashString(key, 2);
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%08x-%04x-4%03x-%04x-%012llx", static_cast<unsigned>(a >> 32),
                static_cast<unsigned>((a >> 16) & 0xFFFF), static_cast<unsigned>(a & 0xFFF),
                static_cast<unsigned>(0x8000 | ((b >> 48) & 0x3FFF)),
                static_cast<unsigned long long>(b & 0xFFFFFFFFFFFFull));
  return buf;
}

std::vector<size_t> SelectKeyframes(const Trajectory& base, const SessionSimOptions& o) {
  std::vector<size_t> idx;
  if (base.empty()) return idx;
  idx.push_back(0);
  for (size_t i = 1; i < base.size(); ++i) {
    if (o.max_keyframes > 0 && static_cast<int>(idx.size()) >= o.max_keyframes) break;
    const auto& last = base[idx.back()];
    const double d = (base[i].pose.translation - last.pose.translation).norm();
    const double a = o.angle_from_heading
                         ? HeadingDiff(base[i].pose, last.pose)
                         : last.pose.rotation.angularDistance(base[i].pose.rotation);
    if (d >= o.keyframe_distance || a >= o.keyframe_angle_deg * kDeg ||
        base[i].t - last.t >= o.keyframe_max_interval) {
      idx.push_back(i);
    }
  }
  return idx;
}

core::StatusOr<SessionSimResult> SimulateSession(const Renderer& renderer, const World& world,
                                                 const Trajectory& base,
                                                 const SessionSimOptions& o) {
  if (base.size() < 2) return core::InvalidArgument("the trajectory has fewer than two poses");
  SessionSimResult r;
  core::CameraCalibration cam = o.camera.width > 0 ? o.camera : DefaultThighCamera();
  if (!o.stereo) cam.stereo_baseline = 0;
  for (size_t i : SelectKeyframes(base, o)) r.ground_truth.push_back(base[i]);
  r.path_length = PathLength(r.ground_truth);

  const core::Pose& p0 = r.ground_truth.front().pose;
  r.world_T_map.translation() = p0.translation;
  r.world_T_map.linear() =
      Eigen::AngleAxisd(Heading(p0), Eigen::Vector3d::UnitZ()).toRotationMatrix();

  std::mt19937_64 rng(Mix(o.seed ^ 0x0D0Eull));
  core::SessionHeader& h = r.session.header;
  h.id = o.id.empty() ? DeterministicUuid(o.name + "/" + std::to_string(o.seed)) : o.id;
  h.name = o.name;
  h.device = o.device;
  h.started_at_ms = o.started_at_ms;
  h.camera = cam;
  h.edges = OdometryEdges(r.ground_truth, o.odometry, &rng);
  if (!o.odometry_source.empty()) {
    std::vector<double> times;
    for (const auto& g : r.ground_truth) times.push_back(g.t);
    auto est = InterpolateAt(o.odometry_source, times, 0.05);
    if (!est.ok()) {
      return core::InvalidArgument("the odometry estimate does not cover the walk: " +
                                   est.status().message());
    }
    for (size_t k = 1; k < est->size(); ++k) {
      h.edges[k - 1].T_from_to = core::Pose::FromIsometry(
          (*est)[k - 1].pose.ToIsometry().inverse() * (*est)[k].pose.ToIsometry());
    }
  }
  auto loops = LoopEdges(r.ground_truth, o.loops, &rng, &r.wrong_loop_edges);
  r.loop_edges = static_cast<int>(loops.size());

  Eigen::Isometry3d T_m_b = r.world_T_map.inverse() * p0.ToIsometry();
  const Eigen::Isometry3d T_bc = cam.T_base_camera.ToIsometry();
  const auto t_start = std::chrono::steady_clock::now();
  for (size_t k = 0; k < r.ground_truth.size(); ++k) {
    if (k > 0) T_m_b = T_m_b * h.edges[k - 1].T_from_to.ToIsometry();
    core::Vertex v;
    v.id = static_cast<int64_t>(k);
    v.timestamp = r.ground_truth[k].t;
    v.T_m_b = core::Pose::FromIsometry(T_m_b);
    const Room* room = RoomAt(world, r.ground_truth[k].pose.translation.head<2>());
    v.label = room ? room->label : "";
    h.vertices.push_back(v);

    const Eigen::Isometry3d T_wc = r.ground_truth[k].pose.ToIsometry() * T_bc;
    const RenderedView view =
        renderer.Render(cam, T_wc, o.depth, Mix(o.seed * 1000003ull + k), o.stereo);
    core::Keyframe kf;
    kf.vertex_id = v.id;
    try {
      kf.color_png = EncodePng(view.color);
      kf.depth_png = EncodePng(DepthToU16(view.depth, cam.depth_scale));
      if (!view.right.empty()) kf.right_png = EncodePng(view.right);
    } catch (const cv::Exception& e) {
      return core::Internal(std::string("PNG encoding failed: ") + e.what());
    }
    kf.cloud = Submap(view.depth, cam, T_bc, o.submap_voxel, std::max(1, o.submap_pixel_step));
    r.session.keyframes.push_back(std::move(kf));
  }
  r.render_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  h.edges.insert(h.edges.end(), loops.begin(), loops.end());
  return r;
}

}  // namespace exomap::sim
