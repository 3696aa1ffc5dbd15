#include "core/terrain/terrain_export.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace exomap::core::terrain {
namespace {

constexpr uint8_t kFreePixel = 254, kOccupiedPixel = 0, kUnknownPixel = 205;
const cv::Vec3b kUnknownColour(128, 128, 128);

// Image row of grid row `row`: images put the highest y at the top.
int ImageRow(const GridGeometry& grid, int row) { return grid.height - 1 - row; }

// Pixel position (sub-pixel) of a map-frame x-y point in a panel starting at column `x0`.
cv::Point2f PixelOf(const GridGeometry& grid, const Eigen::Vector2d& p, int x0) {
  const double col = (p.x() - grid.origin.x()) / grid.resolution;
  const double row = (p.y() - grid.origin.y()) / grid.resolution;
  return {static_cast<float>(x0 + col), static_cast<float>(grid.height - row)};
}

// Elevation as colour (TURBO ramp over the known range), unknown grey.
cv::Mat ElevationPanel(const ElevationMap& map) {
  const GridGeometry& g = map.grid;
  float lo = INFINITY, hi = -INFINITY;
  for (float e : map.elevation)
    if (!std::isnan(e)) lo = std::min(lo, e), hi = std::max(hi, e);
  cv::Mat scaled(g.height, g.width, CV_8UC1, cv::Scalar(0));
  const float span = hi > lo ? hi - lo : 1.0f;
  for (int row = 0; row < g.height; ++row)
    for (int col = 0; col < g.width; ++col) {
      const float e = map.elevation[g.Index(col, row)];
      if (!std::isnan(e)) scaled.at<uint8_t>(ImageRow(g, row), col) = cv::saturate_cast<uint8_t>((e - lo) / span * 255.0f);
    }
  cv::Mat colour;
  cv::applyColorMap(scaled, colour, cv::COLORMAP_TURBO);
  for (int row = 0; row < g.height; ++row)
    for (int col = 0; col < g.width; ++col)
      if (std::isnan(map.elevation[g.Index(col, row)])) colour.at<cv::Vec3b>(ImageRow(g, row), col) = kUnknownColour;
  return colour;
}

// Traversability from red (0) to green (1), unknown grey.
cv::Mat TraversabilityPanel(const ElevationMap& map) {
  const GridGeometry& g = map.grid;
  cv::Mat colour(g.height, g.width, CV_8UC3, cv::Scalar(128, 128, 128));
  for (int row = 0; row < g.height; ++row)
    for (int col = 0; col < g.width; ++col) {
      const float t = map.traversability[g.Index(col, row)];
      if (std::isnan(t)) continue;
      colour.at<cv::Vec3b>(ImageRow(g, row), col) =
          cv::Vec3b(0, cv::saturate_cast<uint8_t>(t * 255.0f), cv::saturate_cast<uint8_t>((1.0f - t) * 255.0f));
    }
  return colour;
}

void DrawPolyline(cv::Mat& image, const GridGeometry& grid, const std::vector<Eigen::Vector2d>& line,
                  int x0, const cv::Scalar& colour, int thickness) {
  for (size_t i = 1; i < line.size(); ++i) {
    cv::line(image, PixelOf(grid, line[i - 1], x0), PixelOf(grid, line[i], x0), colour, thickness,
             cv::LINE_AA);
  }
}

}  // namespace

core::Status WriteNav2Map(const ElevationMap& map, const std::string& dir, const std::string& name,
                          double traversable_threshold) {
  const GridGeometry& g = map.grid;
  if (g.width <= 0 || g.height <= 0) return core::FailedPrecondition("the elevation map is empty");
  if (map.traversability.size() != static_cast<size_t>(g.cell_count()))
    return core::InvalidArgument("traversability layer does not match the grid size");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return core::InvalidArgument("cannot create directory " + dir + ": " + ec.message());
  const std::filesystem::path pgm = std::filesystem::path(dir) / (name + ".pgm");
  const std::filesystem::path yaml = std::filesystem::path(dir) / (name + ".yaml");
  cv::Mat pixels(g.height, g.width, CV_8UC1, cv::Scalar(kUnknownPixel));
  for (int row = 0; row < g.height; ++row)
    for (int col = 0; col < g.width; ++col) {
      const float t = map.traversability[g.Index(col, row)];
      if (std::isnan(t)) continue;
      pixels.at<uint8_t>(ImageRow(g, row), col) =
          t >= traversable_threshold ? kFreePixel : kOccupiedPixel;
    }
  try {  // binary P5, which Nav2's map_server reads
    if (!cv::imwrite(pgm.string(), pixels, {cv::IMWRITE_PXM_BINARY, 1}))
      return core::InvalidArgument("cannot write " + pgm.string());
  } catch (const cv::Exception& e) {
    return core::InvalidArgument("cannot write " + pgm.string() + ": " + e.what());
  }
  std::ofstream out(yaml);
  out.precision(10);
  out << "image: " << name << ".pgm\n"
      << "mode: trinary\n"
      << "resolution: " << g.resolution << "\n"
      << "origin: [" << g.origin.x() << ", " << g.origin.y() << ", 0.0]\n"
      << "negate: 0\n"
      << "occupied_thresh: 0.65\n"
      << "free_thresh: 0.196\n";
  if (!out) return core::InvalidArgument("cannot write " + yaml.string());
  return core::Status::Ok();
}

core::Status WriteTerrainPng(const ElevationMap& map,
                             const std::vector<std::vector<Eigen::Vector2d>>& trajectories,
                             const std::vector<Eigen::Vector2d>& path, const std::string& file) {
  const GridGeometry& g = map.grid;
  if (g.width <= 0 || g.height <= 0) return core::FailedPrecondition("the elevation map is empty");
  if (map.elevation.size() != static_cast<size_t>(g.cell_count()) ||
      map.traversability.size() != static_cast<size_t>(g.cell_count()))
    return core::InvalidArgument("elevation map layers do not match the grid size");
  try {
    const int gap = 10;
    cv::Mat canvas(g.height, 2 * g.width + gap, CV_8UC3, cv::Scalar(255, 255, 255));
    ElevationPanel(map).copyTo(canvas(cv::Rect(0, 0, g.width, g.height)));
    TraversabilityPanel(map).copyTo(canvas(cv::Rect(g.width + gap, 0, g.width, g.height)));
    for (int x0 : {0, g.width + gap}) {
      for (const auto& trajectory : trajectories) DrawPolyline(canvas, g, trajectory, x0, cv::Scalar(255, 255, 255), 1);
      DrawPolyline(canvas, g, path, x0, cv::Scalar(255, 0, 255), 3);
    }
    if (!cv::imwrite(file, canvas)) return core::InvalidArgument("cannot write PNG " + file);
  } catch (const cv::Exception& e) {
    return core::InvalidArgument("cannot write PNG " + file + ": " + e.what());
  }
  return core::Status::Ok();
}

}  // namespace exomap::core::terrain
