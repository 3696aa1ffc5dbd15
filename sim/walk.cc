#include "sim/walk.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <queue>

#include "sim/mesh.h"

namespace exomap::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kMaxYawRate = 100.0 * kDeg;  // rad/s, a person turning on the spot

// The floor map: free cells (before inflation) and the distance to the nearest blocked one.
struct FloorGrid {
  Eigen::Vector2d origin;  // world xy of cell (0, 0)'s corner
  double cell = 0.05;
  int w = 0, h = 0;
  cv::Mat free;      // CV_8U, 1 = walkable
  cv::Mat distance;  // CV_32F metres to the nearest non-walkable cell
  Eigen::Vector2i Cell(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::floor((p.x() - origin.x()) / cell)),
            static_cast<int>(std::floor((p.y() - origin.y()) / cell))};
  }
  Eigen::Vector2d Center(int x, int y) const {
    return origin + Eigen::Vector2d((x + 0.5) * cell, (y + 0.5) * cell);
  }
  bool Inside(const Eigen::Vector2i& c) const {
    return c.x() >= 0 && c.y() >= 0 && c.x() < w && c.y() < h;
  }
};

// Marks the cells whose centres lie in the oriented rectangle (half sizes hx, hy).
void BlockRect(FloorGrid* g, const Eigen::Vector2d& c, double yaw, double hx, double hy) {
  const double r = std::hypot(hx, hy);
  const Eigen::Vector2i lo = g->Cell(c - Eigen::Vector2d(r, r)),
                        hi = g->Cell(c + Eigen::Vector2d(r, r));
  const double cs = std::cos(yaw), sn = std::sin(yaw);
  for (int y = std::max(0, lo.y()); y <= std::min(g->h - 1, hi.y()); ++y) {
    for (int x = std::max(0, lo.x()); x <= std::min(g->w - 1, hi.x()); ++x) {
      const Eigen::Vector2d d = g->Center(x, y) - c;
      if (std::abs(cs * d.x() + sn * d.y()) <= hx && std::abs(-sn * d.x() + cs * d.y()) <= hy) {
        g->free.at<uchar>(y, x) = 0;
      }
    }
  }
}

bool IsDoor(const Opening& o) { return o.bottom <= 0.05 && o.top >= 1.8; }

FloorGrid BuildGrid(const World& world, double cell) {
  FloorGrid g;
  g.cell = cell;
  Eigen::AlignedBox2d box;
  for (const auto& r : world.rooms) {
    for (const auto& p : r.floor) box.extend(p);
  }
  for (const auto& r : world.ramps) {
    box.extend(r.from);
    box.extend(r.to);
  }
  g.origin = box.min() - Eigen::Vector2d(0.5, 0.5);
  g.w = static_cast<int>(std::ceil((box.sizes().x() + 1.0) / cell));
  g.h = static_cast<int>(std::ceil((box.sizes().y() + 1.0) / cell));
  g.free = cv::Mat(g.h, g.w, CV_8U, cv::Scalar(0));
  World floors;
  for (const auto& r : world.rooms) {
    if (r.has_floor) floors.rooms.push_back(r);
  }
  floors.ramps = world.ramps;
  for (int y = 0; y < g.h; ++y) {
    for (int x = 0; x < g.w; ++x) {
      const Eigen::Vector2d c = g.Center(x, y);
      bool on_ramp = false;
      for (const auto& rp : world.ramps) {
        const Eigen::Vector2d d = rp.to - rp.from;
        const double s = (c - rp.from).dot(d.normalized());
        const double lat =
            std::abs((c - rp.from).x() * d.y() - (c - rp.from).y() * d.x()) / d.norm();
        on_ramp |= s >= 0 && s <= d.norm() && lat <= rp.width / 2;
      }
      if (on_ramp || RoomAt(floors, c) != nullptr) g.free.at<uchar>(y, x) = 1;
    }
  }
  for (const auto& wl : world.walls) {
    const Eigen::Vector2d d = wl.to - wl.from;
    const double len = d.norm(), yaw = std::atan2(d.y(), d.x()), ht = wl.thickness / 2;
    const Eigen::Vector2d u = d / len;
    std::vector<std::pair<double, double>> doors;
    for (const auto& o : wl.openings) {
      if (IsDoor(o)) doors.push_back({o.start, o.end});
    }
    std::sort(doors.begin(), doors.end());
    double s = -ht;
    for (auto [a, b] : doors) {
      if (a > s) BlockRect(&g, wl.from + u * (s + a) / 2, yaw, (a - s) / 2, ht);
      s = std::max(s, b);
    }
    if (len + ht > s) BlockRect(&g, wl.from + u * (s + len + ht) / 2, yaw, (len + ht - s) / 2, ht);
  }
  for (const auto& o : world.objects) {
    if (o.position.z() > 1.9) continue;  // above head height
    if (o.kind == "cylinder") {
      BlockRect(&g, o.position.head<2>(), 0, o.size.x() / 2, o.size.x() / 2);
    } else {
      BlockRect(&g, o.position.head<2>(), o.yaw, o.size.x() / 2, o.size.y() / 2);
    }
  }
  cv::distanceTransform(g.free, g.distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  g.distance *= cell;
  return g;
}

bool Clear(const FloorGrid& g, const Eigen::Vector2i& c, double inflation) {
  return g.Inside(c) && g.distance.at<float>(c.y(), c.x()) >= inflation;
}

bool LineClear(const FloorGrid& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
               double inflation) {
  const int n = static_cast<int>(std::ceil((b - a).norm() / (g.cell / 2))) + 1;
  for (int i = 0; i <= n; ++i) {
    if (!Clear(g, g.Cell(a + (b - a) * (double(i) / n)), inflation)) return false;
  }
  return true;
}

// Moves a point onto the nearest clear cell within 0.5 m; false when there is none.
bool Snap(const FloorGrid& g, Eigen::Vector2i* c, double inflation) {
  if (Clear(g, *c, inflation)) return true;
  const int r = static_cast<int>(0.5 / g.cell);
  double best = 1e9;
  Eigen::Vector2i found(-1, -1);
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const Eigen::Vector2i q = *c + Eigen::Vector2i(dx, dy);
      if (dx * dx + dy * dy < best && Clear(g, q, inflation)) {
        best = dx * dx + dy * dy;
        found = q;
      }
    }
  }
  if (found.x() < 0) return false;
  *c = found;
  return true;
}

std::vector<Eigen::Vector2i> AStar(const FloorGrid& g, Eigen::Vector2i s, Eigen::Vector2i t,
                                   double inflation) {
  const int n = g.w * g.h;
  std::vector<float> cost(n, 1e30f);
  std::vector<int> parent(n, -1);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  auto idx = [&](const Eigen::Vector2i& c) { return c.y() * g.w + c.x(); };
  auto heur = [&](int x, int y) {
    const float dx = std::abs(x - t.x()), dy = std::abs(y - t.y());
    return static_cast<float>(std::max(dx, dy) + (M_SQRT2 - 1) * std::min(dx, dy));
  };
  cost[idx(s)] = 0;
  open.push({heur(s.x(), s.y()), idx(s)});
  while (!open.empty()) {
    const auto [f, i] = open.top();
    open.pop();
    const int x = i % g.w, y = i / g.w;
    if (x == t.x() && y == t.y()) break;
    if (f > cost[i] + heur(x, y) + 1e-4f) continue;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const Eigen::Vector2i q(x + dx, y + dy);
        if (!Clear(g, q, inflation)) continue;
        const float c = cost[i] + ((dx != 0 && dy != 0) ? float(M_SQRT2) : 1.0f);
        const int j = idx(q);
        if (c < cost[j]) {
          cost[j] = c;
          parent[j] = i;
          open.push({c + heur(q.x(), q.y()), j});
        }
      }
    }
  }
  std::vector<Eigen::Vector2i> path;
  if (parent[idx(t)] < 0 && s != t) return path;
  for (int i = idx(t); i >= 0; i = parent[i]) path.push_back({i % g.w, i / g.w});
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<Eigen::Vector2d> Shortcut(const FloorGrid& g, const std::vector<Eigen::Vector2d>& p,
                                      double inflation) {
  std::vector<Eigen::Vector2d> out = {p.front()};
  size_t i = 0;
  while (i + 1 < p.size()) {
    size_t j = p.size() - 1;
    while (j > i + 1 && !LineClear(g, p[i], p[j], inflation)) --j;
    out.push_back(p[j]);
    i = j;
  }
  return out;
}

std::vector<Eigen::Vector2d> Chaikin(std::vector<Eigen::Vector2d> p, int iterations) {
  for (int it = 0; it < iterations && p.size() > 2; ++it) {
    std::vector<Eigen::Vector2d> q = {p.front()};
    for (size_t i = 0; i + 1 < p.size(); ++i) {
      q.push_back(0.75 * p[i] + 0.25 * p[i + 1]);
      q.push_back(0.25 * p[i] + 0.75 * p[i + 1]);
    }
    q.push_back(p.back());
    p = q;
  }
  return p;
}

std::vector<Eigen::Vector2d> Resample(const std::vector<Eigen::Vector2d>& p, double ds) {
  std::vector<Eigen::Vector2d> out = {p.front()};
  double carry = 0;
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    const double len = (p[i + 1] - p[i]).norm();
    double s = ds - carry;
    while (s <= len) {
      out.push_back(p[i] + (p[i + 1] - p[i]) * (s / len));
      s += ds;
    }
    carry = len - (s - ds);
  }
  if ((out.back() - p.back()).norm() > 1e-6) out.push_back(p.back());
  return out;
}

core::Pose GaitPose(const Eigen::Vector2d& xy, double yaw, double t, double ground,
                    const GaitOptions& gt) {
  const double ph = 2 * M_PI * gt.stride_hz * t;
  const Eigen::Vector2d left(-std::sin(yaw), std::cos(yaw));
  const Eigen::Vector2d p = xy + left * gt.sway_amplitude * std::sin(ph);
  core::Pose pose;
  pose.translation =
      Eigen::Vector3d(p.x(), p.y(), ground + gt.hip_height + gt.bob_amplitude * std::cos(2 * ph));
  pose.rotation =
      Eigen::AngleAxisd(yaw + gt.yaw_amplitude_deg * kDeg * std::sin(ph),
                        Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(gt.roll_amplitude_deg * kDeg * std::cos(ph), Eigen::Vector3d::UnitX()) *
      Eigen::AngleAxisd((gt.pitch_mean_deg + gt.pitch_amplitude_deg * std::sin(ph)) * kDeg,
                        Eigen::Vector3d::UnitY());
  return pose;
}

}  // namespace

core::StatusOr<WalkSpec> LoadWalkYaml(const std::filesystem::path& path) {
  WalkSpec w;
  try {
    YAML::Node n = YAML::LoadFile(path.string());
    if (n["waypoints"]) {
      for (const auto& p : n["waypoints"]) {
        if (!p.IsSequence() || p.size() != 2) {
          return core::InvalidArgument(path.string() + ": each waypoint must be [x, y]");
        }
        w.waypoints.push_back({p[0].as<double>(), p[1].as<double>()});
      }
    }
    if (n["speed"]) w.speed = n["speed"].as<double>();
    if (n["start_time"]) w.start_time = n["start_time"].as<double>();
    if (n["keyframe_distance"]) w.keyframe_distance = n["keyframe_distance"].as<double>();
    if (n["keyframe_angle_deg"]) w.keyframe_angle_deg = n["keyframe_angle_deg"].as<double>();
    if (n["trajectory"]) w.trajectory = path.parent_path() / n["trajectory"].as<std::string>();
    if (n["estimate"]) w.estimate = path.parent_path() / n["estimate"].as<std::string>();
    if (const auto t = n["transform"]) {
      if (t["translation"]) {
        const auto tr = t["translation"];
        w.world_T_trajectory.translation() =
            Eigen::Vector3d(tr[0].as<double>(), tr[1].as<double>(), tr[2].as<double>());
      }
      if (t["yaw_deg"]) {
        w.world_T_trajectory.linear() =
            Eigen::AngleAxisd(t["yaw_deg"].as<double>() * kDeg, Eigen::Vector3d::UnitZ())
                .toRotationMatrix();
      }
    }
  } catch (const YAML::Exception& e) {
    return core::InvalidArgument(path.string() + ": " + e.what());
  }
  if (w.waypoints.size() < 2 && w.trajectory.empty()) {
    return core::InvalidArgument(path.string() + ": needs >= 2 waypoints or a trajectory file");
  }
  if (!(w.speed > 0)) return core::InvalidArgument(path.string() + ": speed must be > 0");
  return w;
}

core::StatusOr<std::vector<Eigen::Vector2d>> PlanPath(const World& world,
                                                      const std::vector<Eigen::Vector2d>& wps,
                                                      const PlanOptions& opt) {
  if (wps.size() < 2) return core::InvalidArgument("a walk needs at least two waypoints");
  const FloorGrid g = BuildGrid(world, opt.cell);
  std::vector<Eigen::Vector2d> path;
  for (size_t k = 0; k + 1 < wps.size(); ++k) {
    Eigen::Vector2i a = g.Cell(wps[k]), b = g.Cell(wps[k + 1]);
    if (!Snap(g, &a, opt.inflation)) {
      return core::InvalidArgument("waypoint " + std::to_string(k) + " is blocked");
    }
    if (!Snap(g, &b, opt.inflation)) {
      return core::InvalidArgument("waypoint " + std::to_string(k + 1) + " is blocked");
    }
    const auto cells = AStar(g, a, b, opt.inflation);
    if (cells.empty()) {
      return core::InvalidArgument("no free path from waypoint " + std::to_string(k) + " to " +
                                   std::to_string(k + 1));
    }
    std::vector<Eigen::Vector2d> pts;
    for (const auto& c : cells) pts.push_back(g.Center(c.x(), c.y()));
    pts = Shortcut(g, pts, opt.inflation);
    if (!path.empty()) pts.erase(pts.begin());
    path.insert(path.end(), pts.begin(), pts.end());
  }
  return Chaikin(path, 4);
}

double Heading(const core::Pose& pose) {
  const Eigen::Vector3d x = pose.rotation * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

core::StatusOr<Trajectory> MakeBaseTrajectory(const World& world, const WalkSpec& walk,
                                              const PlanOptions& plan, const GaitOptions& gait) {
  Trajectory traj;
  if (!walk.trajectory.empty()) {
    auto given = core::ReadTum(walk.trajectory);
    if (!given.ok()) return given.status();
    if (given->empty()) return core::InvalidArgument(walk.trajectory.string() + ": no poses");
    for (auto sp : *given) {
      sp.pose = core::Pose::FromIsometry(walk.world_T_trajectory * sp.pose.ToIsometry());
      traj.push_back(sp);
    }
    return traj;
  }
  auto path = PlanPath(world, walk.waypoints, plan);
  if (!path.ok()) return path.status();
  const double ds = walk.speed / plan.sample_hz;
  const auto pts = Resample(*path, ds);
  const int look = std::max(1, static_cast<int>(0.25 / ds));
  double t = walk.start_time, prev_yaw = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d d =
        pts[std::min(pts.size() - 1, i + look)] - pts[i >= size_t(look) ? i - look : 0];
    double yaw = d.norm() > 1e-9 ? std::atan2(d.y(), d.x()) : prev_yaw;
    if (i > 0) {
      yaw = prev_yaw + std::remainder(yaw - prev_yaw, 2 * M_PI);  // continuous heading
      double dt = std::max((pts[i] - pts[i - 1]).norm() / walk.speed,
                           std::abs(yaw - prev_yaw) / kMaxYawRate);
      // Turning on the spot: add samples while the heading catches up.
      const int turns = static_cast<int>(dt * plan.sample_hz);
      for (int k = 1; k < turns; ++k) {
        const double yk = prev_yaw + (yaw - prev_yaw) * k / turns;
        traj.push_back({t + k / plan.sample_hz, GaitPose(pts[i - 1], yk, t + k / plan.sample_hz,
                                                         GroundHeight(world, pts[i - 1]), gait)});
      }
      t += std::max(dt, 1.0 / plan.sample_hz);
    }
    traj.push_back({t, GaitPose(pts[i], yaw, t, GroundHeight(world, pts[i]), gait)});
    prev_yaw = yaw;
  }
  return traj;
}

}  // namespace exomap::sim
