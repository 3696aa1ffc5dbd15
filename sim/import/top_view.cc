#include "sim/import/top_view.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace exomap::sim {
namespace {

// World (x, y) to pixel mapping.
struct Frame {
  double x0 = 0, y1 = 0, s = 1;
  int margin = 0;
  cv::Point Px(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::lround(margin + (p.x() - x0) * s)),
            static_cast<int>(std::lround(margin + (y1 - p.y()) * s))};
  }
};

void Extend(const Eigen::Vector2d& p, Eigen::Vector2d* lo, Eigen::Vector2d* hi) {
  *lo = lo->cwiseMin(p);
  *hi = hi->cwiseMax(p);
}

// Corners of a rectangle centred at c with half sizes h, rotated by yaw.
std::vector<Eigen::Vector2d> Corners(const Eigen::Vector2d& c, const Eigen::Vector2d& h,
                                     double yaw) {
  const Eigen::Rotation2Dd r(yaw);
  return {c + r * Eigen::Vector2d(-h.x(), -h.y()), c + r * Eigen::Vector2d(h.x(), -h.y()),
          c + r * Eigen::Vector2d(h.x(), h.y()), c + r * Eigen::Vector2d(-h.x(), h.y())};
}

void FillPoly(cv::Mat* img, const Frame& f, const std::vector<Eigen::Vector2d>& pts,
              const cv::Scalar& fill, const cv::Scalar& edge) {
  std::vector<cv::Point> px;
  for (const auto& p : pts) px.push_back(f.Px(p));
  std::vector<std::vector<cv::Point>> polys{px};
  if (fill[0] >= 0) cv::fillPoly(*img, polys, fill, cv::LINE_AA);
  if (edge[0] >= 0) cv::polylines(*img, polys, true, edge, 1, cv::LINE_AA);
}

// A pale colour from a label, stable across runs.
cv::Scalar LabelColor(const std::string& label) {
  uint32_t h = 2166136261u;
  for (char c : label) h = (h ^ static_cast<uint8_t>(c)) * 16777619u;
  return cv::Scalar(190 + h % 60, 190 + (h >> 8) % 60, 190 + (h >> 16) % 60);
}

void DrawText(cv::Mat* img, const std::string& text, cv::Point at, double scale) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base);
  at.x -= sz.width / 2;
  cv::putText(*img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 3,
              cv::LINE_AA);
  cv::putText(*img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(40, 40, 40), 1,
              cv::LINE_AA);
}

void DrawRooms(cv::Mat* img, const Frame& f, const World& w, const TopViewOptions& o) {
  for (const Room& r : w.rooms) {  // floors first (grey), then labelled areas over them
    if (r.has_floor && r.label.empty()) FillPoly(img, f, r.floor, {235, 235, 235}, {-1});
  }
  for (const Room& r : w.rooms) {
    if (!r.label.empty()) FillPoly(img, f, r.floor, LabelColor(r.label), {160, 160, 160});
  }
}

// Draws a wall as solid pieces between its openings; windows as a thin line.
void DrawWall(cv::Mat* img, const Frame& f, const Wall& wall) {
  const Eigen::Vector2d d = wall.to - wall.from;
  const double len = d.norm();
  if (len <= 0) return;
  const Eigen::Vector2d u = d / len;
  const double yaw = std::atan2(u.y(), u.x());
  std::vector<std::pair<double, double>> doors;
  for (const Opening& op : wall.openings) {
    if (op.bottom <= 0.05) doors.push_back({op.start, op.end});
  }
  std::sort(doors.begin(), doors.end());
  double at = 0;
  auto piece = [&](double a, double b) {
    if (b - a <= 1e-6) return;
    const Eigen::Vector2d c = wall.from + u * (0.5 * (a + b));
    FillPoly(img, f, Corners(c, {0.5 * (b - a), 0.5 * wall.thickness}, yaw), {60, 60, 60},
             {30, 30, 30});
  };
  // The slab extends thickness/2 past both ends of its segment (mesh.h).
  const double ext = 0.5 * wall.thickness;
  at = -ext;
  for (const auto& [s, e] : doors) {
    piece(at, std::clamp(s, at, len + ext));
    at = std::max(at, std::min(e, len + ext));
  }
  piece(at, len + ext);
}

void DrawObject(cv::Mat* img, const Frame& f, const Object& o, const TopViewOptions& opt) {
  const Eigen::Vector2d c = o.position.head<2>();
  const Eigen::Vector2d h = 0.5 * o.size.head<2>();
  if (o.kind == "cylinder") {
    cv::circle(*img, f.Px(c), std::max(1, static_cast<int>(h.x() * f.s)), {70, 120, 170},
               cv::FILLED, cv::LINE_AA);
  } else if (o.kind == "table") {  // top as an outline, legs solid: the top overhangs floor
    FillPoly(img, f, Corners(c, h, o.yaw), {170, 210, 230}, {40, 90, 140});
    const double li = o.leg_inset + 0.5 * o.leg_size;
    for (const auto& lc : Corners(c, h - Eigen::Vector2d(li, li), o.yaw)) {
      FillPoly(img, f, Corners(lc, {0.5 * o.leg_size, 0.5 * o.leg_size}, o.yaw), {40, 90, 140},
               {-1});
    }
  } else {
    FillPoly(img, f, Corners(c, h, o.yaw), {90, 140, 190}, {30, 70, 110});
  }
  if (opt.draw_object_names) DrawText(img, o.name, f.Px(c), 0.35);
}

void DrawRamp(cv::Mat* img, const Frame& f, const Ramp& r) {
  const Eigen::Vector2d d = r.to - r.from;
  const double len = d.norm();
  if (len <= 0) return;
  const double yaw = std::atan2(d.y(), d.x());
  FillPoly(img, f, Corners(0.5 * (r.from + r.to), {0.5 * len, 0.5 * r.width}, yaw),
           {200, 230, 200}, {60, 120, 60});
  const int n = std::max(r.steps, 4);
  const Eigen::Vector2d side = Eigen::Rotation2Dd(yaw) * Eigen::Vector2d(0, 0.5 * r.width);
  for (int i = 1; i < n; ++i) {
    const Eigen::Vector2d p = r.from + d * (static_cast<double>(i) / n);
    cv::line(*img, f.Px(p - side), f.Px(p + side), {60, 120, 60}, 1, cv::LINE_AA);
  }
  cv::arrowedLine(*img, f.Px(r.from), f.Px(r.to), {30, 90, 30}, 1, cv::LINE_AA, 0, 0.2);
}

void DrawPath(cv::Mat* img, const Frame& f, const TopViewPath& p) {
  std::vector<cv::Point> px;
  for (const auto& q : p.points) px.push_back(f.Px(q));
  if (px.size() >= 2) cv::polylines(*img, px, false, p.color, 2, cv::LINE_AA);
  for (const auto& m : p.markers) cv::circle(*img, f.Px(m), 3, p.color, cv::FILLED, cv::LINE_AA);
  if (!px.empty()) {
    cv::circle(*img, px.front(), 6, {0, 170, 0}, cv::FILLED, cv::LINE_AA);  // start
    cv::circle(*img, px.back(), 6, {0, 0, 210}, cv::FILLED, cv::LINE_AA);   // end
  }
}

void DrawScaleBar(cv::Mat* img, const Frame& f) {
  const double metres = f.s * 1 >= 40 ? 1 : (f.s * 5 >= 40 ? 5 : 10);
  const int len = static_cast<int>(metres * f.s);
  const cv::Point a(f.margin, img->rows - f.margin / 2 - 2);
  cv::line(*img, a, a + cv::Point(len, 0), {0, 0, 0}, 2);
  cv::putText(*img, std::to_string(static_cast<int>(metres)) + " m",
              a + cv::Point(len + 6, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
}

}  // namespace

core::StatusOr<cv::Mat> RenderTopView(const World& world, const std::vector<TopViewPath>& paths,
                                      const TopViewOptions& o) {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector2d lo(inf, inf), hi(-inf, -inf);
  for (const Room& r : world.rooms) {
    for (const auto& p : r.floor) Extend(p, &lo, &hi);
  }
  for (const Wall& w : world.walls) {
    Extend(w.from, &lo, &hi);
    Extend(w.to, &lo, &hi);
  }
  for (const Object& ob : world.objects) Extend(ob.position.head<2>(), &lo, &hi);
  for (const TopViewPath& p : paths) {
    for (const auto& q : p.points) Extend(q, &lo, &hi);
  }
  if (!(hi.x() >= lo.x() && hi.y() >= lo.y())) {
    return core::InvalidArgument("top view: the world has nothing to draw (no rooms or walls)");
  }
  if (!(o.pixels_per_metre > 0) || o.max_side_px < 64 || o.margin_px < 0) {
    return core::InvalidArgument("top view: pixels_per_metre must be > 0, max_side_px >= 64");
  }
  const Eigen::Vector2d ext = (hi - lo).cwiseMax(Eigen::Vector2d(0.5, 0.5));
  Frame f;
  f.s = std::min(o.pixels_per_metre, (o.max_side_px - 2.0 * o.margin_px) / ext.maxCoeff());
  f.x0 = lo.x();
  f.y1 = hi.y();
  f.margin = o.margin_px;
  cv::Mat img;
  try {
    img = cv::Mat(static_cast<int>(ext.y() * f.s) + 2 * o.margin_px + 1,
                  static_cast<int>(ext.x() * f.s) + 2 * o.margin_px + 1, CV_8UC3,
                  cv::Scalar(255, 255, 255));
    DrawRooms(&img, f, world, o);
    for (const Ramp& r : world.ramps) DrawRamp(&img, f, r);
    for (const Object& ob : world.objects) DrawObject(&img, f, ob, o);
    for (const Wall& w : world.walls) DrawWall(&img, f, w);
    for (const TopViewPath& p : paths) DrawPath(&img, f, p);
    if (o.draw_room_names) {
      for (const Room& r : world.rooms) {
        if (r.label.empty() || r.floor.empty()) continue;
        Eigen::Vector2d c = Eigen::Vector2d::Zero();
        for (const auto& p : r.floor) c += p;
        DrawText(&img, r.name == r.label ? r.label : r.name + " (" + r.label + ")",
                 f.Px(c / static_cast<double>(r.floor.size())), 0.45);
      }
    }
    if (!o.title.empty()) {
      cv::putText(img, o.title, {o.margin_px, std::max(14, o.margin_px - 6)},
                  cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
    }
    DrawScaleBar(&img, f);
  } catch (const cv::Exception& e) {
    return core::Internal(std::string("top view: OpenCV failed: ") + e.what());
  }
  return img;
}

core::Status WriteTopViewPng(const World& world, const std::vector<TopViewPath>& paths,
                             const TopViewOptions& options, const std::filesystem::path& out) {
  core::StatusOr<cv::Mat> img = RenderTopView(world, paths, options);
  if (!img.ok()) return img.status();
  try {
    std::error_code ec;
    if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path(), ec);
    if (!cv::imwrite(out.string(), *img, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
      return core::FailedPrecondition("cannot write PNG " + out.string());
    }
  } catch (const cv::Exception& e) {
    return core::FailedPrecondition("cannot write PNG " + out.string() + ": " + e.what());
  }
  return core::Status::Ok();
}

}  // namespace exomap::sim
