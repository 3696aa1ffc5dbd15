#pragma once
// Place labels for imported buildings: a small YAML side file of labelled rectangles,
//   rooms:                      # (or the list itself at the top level)
//     - {label: office, name: office_a, min: [1.0, 2.0], max: [5.0, 6.0]}
// turned into label-only rooms of a World (no floor or ceiling surface of their own).

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "sim/world.h"

namespace exomap::sim {

// One labelled axis-aligned rectangle in the world frame, metres.
struct LabelledRect {
  std::string label;  // place label, e.g. "office"
  std::string name;   // unique room name, e.g. "office_a"
  Eigen::Vector2d min = Eigen::Vector2d::Zero();
  Eigen::Vector2d max = Eigen::Vector2d::Zero();
};

// Parses the labels YAML text; errors name `source_name` and the entry's index.
core::StatusOr<std::vector<LabelledRect>> ParsePlaceLabels(const std::string& text,
                                                           const std::string& source_name);

// Reads a labels file; errors name the file.
core::StatusOr<std::vector<LabelledRect>> ReadPlaceLabels(const std::filesystem::path& path);

// Returns label-only rooms (has_floor = has_ceiling = false) for the rectangles, with the
// given floor and ceiling heights, in file order.
std::vector<Room> RoomsFromLabels(const std::vector<LabelledRect>& rects, double floor_z,
                                  double ceiling_z);

}  // namespace exomap::sim
