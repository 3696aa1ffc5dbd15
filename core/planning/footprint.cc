#include "core/planning/footprint.h"

#include <algorithm>
#include <cmath>

namespace exomap::core::planning {

FootprintChecker::FootprintChecker(const NavigationGrid& nav, const PlannerOptions& options)
    : nav_(nav),
      half_x_(0.5 * options.footprint_x),
      half_y_(0.5 * options.footprint_y),
      circum_(options.CircumRadius()),
      in_(options.InRadius()),
      cell_slack_(0.5 * std::sqrt(2.0) * nav.grid.resolution) {}

bool FootprintChecker::IsValid(double x, double y, double yaw) const {
  const Eigen::Vector2i cell = nav_.grid.CellOf(x, y);
  if (!nav_.IsFree(cell.x(), cell.y())) return false;
  // The nearest non-free cell centre lies at least c - slack and at most c + slack from (x, y).
  const double c = nav_.clearance[nav_.grid.Index(cell.x(), cell.y())];
  if (c - cell_slack_ > circum_) return true;  // outside the circumscribed circle
  if (c + cell_slack_ < in_) return false;      // inside the inscribed circle
  return ExactCheck(x, y, yaw);
}

bool FootprintChecker::ExactCheck(double x, double y, double yaw) const {
  const terrain::GridGeometry& g = nav_.grid;
  const double cs = std::cos(yaw), sn = std::sin(yaw);
  const double ex = std::abs(cs) * half_x_ + std::abs(sn) * half_y_;
  const double ey = std::abs(sn) * half_x_ + std::abs(cs) * half_y_;
  const double r = g.resolution;
  const int c0 = static_cast<int>(std::ceil((x - ex - g.origin.x()) / r - 0.5));
  const int c1 = static_cast<int>(std::floor((x + ex - g.origin.x()) / r - 0.5));
  const int r0 = static_cast<int>(std::ceil((y - ey - g.origin.y()) / r - 0.5));
  const int r1 = static_cast<int>(std::floor((y + ey - g.origin.y()) / r - 0.5));
  constexpr double kEps = 1e-9;
  for (int row = r0; row <= r1; ++row) {
    const double dy = g.origin.y() + (row + 0.5) * r - y;
    for (int col = c0; col <= c1; ++col) {
      const double dx = g.origin.x() + (col + 0.5) * r - x;
      const double u = dx * cs + dy * sn, v = -dx * sn + dy * cs;
      if (std::abs(u) > half_x_ + kEps || std::abs(v) > half_y_ + kEps) continue;
      if (!nav_.IsFree(col, row)) return false;
    }
  }
  return true;
}

bool FootprintChecker::IsMotionValid(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const Eigen::Vector2d d = b - a;
  const double length = d.norm();
  if (length < 1e-12) return IsValidAtSomeYaw(a.x(), a.y());  // no motion: any yaw will do
  const double yaw = std::atan2(d.y(), d.x());
  const double step = nav_.grid.resolution;
  double s = 0;
  while (true) {
    const Eigen::Vector2d p = a + d * (std::min(s, length) / length);
    if (!IsValid(p.x(), p.y(), yaw)) return false;
    if (s >= length) return true;
    // Clearance is 1-Lipschitz: poses within `margin` of p are accepted without a look.
    const double margin = nav_.ClearanceAt(p.x(), p.y()) - cell_slack_ - circum_;
    s = std::min(length, s + std::max(step, margin));
  }
}

bool FootprintChecker::IsValidAtSomeYaw(double x, double y) const {
  const double range = half_x_ == half_y_ ? M_PI / 2 : M_PI;
  constexpr int kSteps = 18;
  for (int i = 0; i < kSteps; ++i) {
    if (IsValid(x, y, range * i / kSteps)) return true;
  }
  return false;
}

}  // namespace exomap::core::planning
