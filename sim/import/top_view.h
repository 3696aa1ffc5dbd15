#pragma once
// Top-view picture of a world: floor plan with walls (door gaps), furniture, ramps,
// labelled rooms and optionally a walk path, for documentation and eyeballing imports.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "sim/world.h"

namespace exomap::sim {

// Picture size and content.
struct TopViewOptions {
  double pixels_per_metre = 40;  // scale; reduced to fit max_side_px
  int max_side_px = 1600;        // the longer image side never exceeds this
  int margin_px = 24;
  bool draw_room_names = true;
  bool draw_object_names = false;
  std::string title;  // drawn in the top-left corner when non-empty
};

// A path to draw over the plan (x, y in the world frame); `markers` are drawn as dots.
struct TopViewPath {
  std::vector<Eigen::Vector2d> points;
  std::vector<Eigen::Vector2d> markers;  // e.g. waypoints or keyframe positions
  cv::Scalar color = cv::Scalar(200, 80, 0);  // BGR
};

// Renders the plan as a BGR image; x grows to the right, y grows upwards.
core::StatusOr<cv::Mat> RenderTopView(const World& world, const std::vector<TopViewPath>& paths,
                                      const TopViewOptions& options);

// Renders and writes a PNG; errors name the file.
core::Status WriteTopViewPng(const World& world, const std::vector<TopViewPath>& paths,
                             const TopViewOptions& options, const std::filesystem::path& out);

}  // namespace exomap::sim
