#pragma once
// A tiny ray caster over axis-aligned boxes, for change-detection tests: scans what a
// sensor at a point would see of a room with furniture (nearest hit per ray only).

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "core/change/change_detection.h"

namespace exomap::core::change::testing {

using Box = Eigen::AlignedBox3d;

// Distance along the unit ray (origin, dir) to the box's surface, when it is hit in front.
inline std::optional<double> HitDistance(const Box& box, const Eigen::Vector3d& origin,
                                         const Eigen::Vector3d& dir) {
  double t0 = 0, t1 = std::numeric_limits<double>::max();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(dir[a]) < 1e-12) {
      if (origin[a] < box.min()[a] || origin[a] > box.max()[a]) return std::nullopt;
      continue;
    }
    double near = (box.min()[a] - origin[a]) / dir[a], far = (box.max()[a] - origin[a]) / dir[a];
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
    if (t0 > t1) return std::nullopt;
  }
  return t0 > 1e-9 ? std::optional<double>(t0) : std::nullopt;
}

// The points a sensor at `origin` sees: one ray per `step_deg` of azimuth (full circle) and
// elevation (-70..+70 degrees), nearest box hit, within max_range.
inline PlacedScan ScanBoxes(const std::vector<Box>& boxes, const Eigen::Vector3d& origin,
                            double step_deg = 1.0, double max_range = 5.0) {
  PlacedScan scan;
  scan.origin = origin;
  const double deg = M_PI / 180.0;
  for (double el = -70; el <= 70; el += step_deg) {
    for (double az = 0; az < 360; az += step_deg) {
      const Eigen::Vector3d dir(std::cos(el * deg) * std::cos(az * deg),
                                std::cos(el * deg) * std::sin(az * deg), std::sin(el * deg));
      double best = std::numeric_limits<double>::max();
      for (const auto& box : boxes) {
        if (auto t = HitDistance(box, origin, dir)) best = std::min(best, *t);
      }
      if (best <= max_range) scan.points.push_back((origin + best * dir).cast<float>());
    }
  }
  return scan;
}

// A closed 6 x 6 x 2.5 m room centred on (cx, cy): floor, ceiling and four 10 cm walls.
inline std::vector<Box> Room(double cx, double cy) {
  const double h = 3.0, z = 2.5, t = 0.1;
  auto box = [&](double x0, double y0, double z0, double x1, double y1, double z1) {
    return Box(Eigen::Vector3d(cx + x0, cy + y0, z0), Eigen::Vector3d(cx + x1, cy + y1, z1));
  };
  return {box(-h, -h, -t, h, h, 0),   box(-h, -h, z, h, h, z + t),  box(-h - t, -h, 0, -h, h, z),
          box(h, -h, 0, h + t, h, z), box(-h, -h - t, 0, h, -h, z), box(-h, h, 0, h, h + t, z)};
}

// A 0.6 x 0.6 x 0.8 m box standing on the floor at (x, y).
inline Box Crate(double x, double y) {
  return Box(Eigen::Vector3d(x - 0.3, y - 0.3, 0), Eigen::Vector3d(x + 0.3, y + 0.3, 0.8));
}

// Distance from p to the box (0 inside).
inline double DistanceToBox(const Box& box, const Eigen::Vector3f& p) {
  return box.exteriorDistance(p.cast<double>());
}

}  // namespace exomap::core::change::testing
