#include "sim/import/place_labels.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <sstream>

namespace exomap::sim {
namespace {

using core::InvalidArgument;
using core::StatusOr;

// Reads a two-number YAML sequence into `out`; false when it is not one.
bool ReadXY(const YAML::Node& node, Eigen::Vector2d* out) {
  if (!node || !node.IsSequence() || node.size() != 2) return false;
  (*out)[0] = node[0].as<double>();
  (*out)[1] = node[1].as<double>();
  return true;
}

StatusOr<LabelledRect> ParseRect(const YAML::Node& n, const std::string& where) {
  if (!n.IsMap()) return InvalidArgument(where + ": expected a map {label, name, min, max}");
  LabelledRect r;
  if (!n["label"] || !n["label"].IsScalar()) return InvalidArgument(where + ": missing 'label'");
  r.label = n["label"].as<std::string>();
  r.name = n["name"] && n["name"].IsScalar() ? n["name"].as<std::string>() : r.label;
  if (!ReadXY(n["min"], &r.min)) return InvalidArgument(where + ": 'min' must be [x, y]");
  if (!ReadXY(n["max"], &r.max)) return InvalidArgument(where + ": 'max' must be [x, y]");
  if (!(r.max.x() > r.min.x() && r.max.y() > r.min.y())) {
    return InvalidArgument(where + ": 'max' must exceed 'min' in x and y");
  }
  return r;
}

}  // namespace

StatusOr<std::vector<LabelledRect>> ParsePlaceLabels(const std::string& text,
                                                     const std::string& source_name) {
  std::vector<LabelledRect> out;
  try {
    YAML::Node root = YAML::Load(text);
    YAML::Node list = root.IsMap() ? root["rooms"] : root;
    if (!list || !list.IsSequence()) {
      return InvalidArgument(source_name + ": expected a list of rooms (or a 'rooms:' list)");
    }
    std::set<std::string> names;
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string where = source_name + ": rooms[" + std::to_string(i) + "]";
      StatusOr<LabelledRect> r = ParseRect(list[i], where);
      if (!r.ok()) return r.status();
      if (!names.insert(r->name).second) {
        return InvalidArgument(where + ": duplicate room name '" + r->name + "'");
      }
      out.push_back(*r);
    }
  } catch (const YAML::Exception& e) {
    return InvalidArgument(source_name + ": " + e.what());
  }
  return out;
}

StatusOr<std::vector<LabelledRect>> ReadPlaceLabels(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return core::NotFound("cannot open labels file " + path.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ParsePlaceLabels(ss.str(), path.string());
}

std::vector<Room> RoomsFromLabels(const std::vector<LabelledRect>& rects, double floor_z,
                                  double ceiling_z) {
  std::vector<Room> rooms;
  for (const LabelledRect& r : rects) {
    Room room;
    room.name = r.name;
    room.label = r.label;
    room.floor = {{r.min.x(), r.min.y()},
                  {r.max.x(), r.min.y()},
                  {r.max.x(), r.max.y()},
                  {r.min.x(), r.max.y()}};
    room.floor_z = floor_z;
    room.ceiling_z = ceiling_z;
    room.has_floor = false;
    room.has_ceiling = false;
    rooms.push_back(room);
  }
  return rooms;
}

}  // namespace exomap::sim
