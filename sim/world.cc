#include "sim/world.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace exomap::sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

Eigen::Vector2d ReadVec2(const YAML::Node& n) {
  if (!n.IsSequence() || n.size() != 2) throw YAML::Exception(n.Mark(), "expected [x, y]");
  return {n[0].as<double>(), n[1].as<double>()};
}

Eigen::Vector3d ReadVec3(const YAML::Node& n) {
  if (!n.IsSequence() || n.size() != 3) throw YAML::Exception(n.Mark(), "expected [x, y, z]");
  return {n[0].as<double>(), n[1].as<double>(), n[2].as<double>()};
}

template <typename T>
void Get(const YAML::Node& n, const char* key, T* out) {
  if (n[key]) *out = n[key].as<T>();
}

Texture ReadTexture(const YAML::Node& n) {
  Texture t;
  Get(n, "id", &t.id);
  Get(n, "type", &t.type);
  if (n["color"]) t.color = ReadVec3(n["color"]);
  Get(n, "seed", &t.seed);
  Get(n, "tile_size_m", &t.tile_size_m);
  Get(n, "image", &t.image);
  return t;
}

Room ReadRoom(const YAML::Node& n) {
  Room r;
  Get(n, "name", &r.name);
  Get(n, "label", &r.label);
  if (n["floor"]) {
    for (const auto& p : n["floor"]) r.floor.push_back(ReadVec2(p));
  }
  Get(n, "floor_z", &r.floor_z);
  Get(n, "ceiling_z", &r.ceiling_z);
  Get(n, "has_floor", &r.has_floor);
  Get(n, "has_ceiling", &r.has_ceiling);
  Get(n, "floor_texture", &r.floor_texture);
  Get(n, "ceiling_texture", &r.ceiling_texture);
  return r;
}

Wall ReadWall(const YAML::Node& n) {
  Wall w;
  if (n["from"]) w.from = ReadVec2(n["from"]);
  if (n["to"]) w.to = ReadVec2(n["to"]);
  Get(n, "base_z", &w.base_z);
  Get(n, "height", &w.height);
  Get(n, "thickness", &w.thickness);
  Get(n, "texture", &w.texture);
  if (n["openings"]) {
    for (const auto& o : n["openings"]) {
      Opening op;
      Get(o, "start", &op.start);
      Get(o, "end", &op.end);
      Get(o, "bottom", &op.bottom);
      Get(o, "top", &op.top);
      w.openings.push_back(op);
    }
  }
  return w;
}

Object ReadObject(const YAML::Node& n) {
  Object o;
  Get(n, "name", &o.name);
  Get(n, "kind", &o.kind);
  if (n["position"]) o.position = ReadVec3(n["position"]);
  double yaw_deg = 0;
  Get(n, "yaw_deg", &yaw_deg);
  o.yaw = yaw_deg * kDegToRad;
  if (n["size"]) o.size = ReadVec3(n["size"]);
  Get(n, "top_thickness", &o.top_thickness);
  Get(n, "leg_size", &o.leg_size);
  Get(n, "leg_inset", &o.leg_inset);
  Get(n, "texture", &o.texture);
  return o;
}

Ramp ReadRamp(const YAML::Node& n) {
  Ramp r;
  Get(n, "name", &r.name);
  if (n["from"]) r.from = ReadVec2(n["from"]);
  if (n["to"]) r.to = ReadVec2(n["to"]);
  Get(n, "width", &r.width);
  Get(n, "z_from", &r.z_from);
  Get(n, "z_to", &r.z_to);
  Get(n, "steps", &r.steps);
  Get(n, "texture", &r.texture);
  return r;
}

void EmitVec(YAML::Emitter& e, const Eigen::Vector2d& v) {
  e << YAML::Flow << YAML::BeginSeq << v.x() << v.y() << YAML::EndSeq;
}
void EmitVec(YAML::Emitter& e, const Eigen::Vector3d& v) {
  e << YAML::Flow << YAML::BeginSeq << v.x() << v.y() << v.z() << YAML::EndSeq;
}

void EmitTextures(YAML::Emitter& e, const World& w) {
  e << YAML::Key << "textures" << YAML::Value << YAML::BeginSeq;
  for (const auto& t : w.textures) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << t.id << YAML::Key
      << "type" << YAML::Value << t.type << YAML::Key << "color" << YAML::Value;
    EmitVec(e, t.color);
    e << YAML::Key << "seed" << YAML::Value << t.seed << YAML::Key << "tile_size_m" << YAML::Value
      << t.tile_size_m;
    if (!t.image.empty()) e << YAML::Key << "image" << YAML::Value << t.image;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
}

void EmitRooms(YAML::Emitter& e, const World& w) {
  e << YAML::Key << "rooms" << YAML::Value << YAML::BeginSeq;
  for (const auto& r : w.rooms) {
    e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << r.name << YAML::Key << "label"
      << YAML::Value << r.label << YAML::Key << "floor" << YAML::Value << YAML::Flow
      << YAML::BeginSeq;
    for (const auto& p : r.floor) EmitVec(e, p);
    e << YAML::EndSeq << YAML::Key << "floor_z" << YAML::Value << r.floor_z << YAML::Key
      << "ceiling_z" << YAML::Value << r.ceiling_z << YAML::Key << "has_floor" << YAML::Value
      << r.has_floor << YAML::Key << "has_ceiling" << YAML::Value << r.has_ceiling << YAML::Key
      << "floor_texture" << YAML::Value << r.floor_texture << YAML::Key << "ceiling_texture"
      << YAML::Value << r.ceiling_texture << YAML::EndMap;
  }
  e << YAML::EndSeq;
}

void EmitWalls(YAML::Emitter& e, const World& w) {
  e << YAML::Key << "walls" << YAML::Value << YAML::BeginSeq;
  for (const auto& wl : w.walls) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "from" << YAML::Value;
    EmitVec(e, wl.from);
    e << YAML::Key << "to" << YAML::Value;
    EmitVec(e, wl.to);
    e << YAML::Key << "base_z" << YAML::Value << wl.base_z << YAML::Key << "height" << YAML::Value
      << wl.height << YAML::Key << "thickness" << YAML::Value << wl.thickness << YAML::Key
      << "texture" << YAML::Value << wl.texture;
    if (!wl.openings.empty()) {
      e << YAML::Key << "openings" << YAML::Value << YAML::BeginSeq;
      for (const auto& o : wl.openings) {
        e << YAML::BeginMap << YAML::Key << "start" << YAML::Value << o.start << YAML::Key << "end"
          << YAML::Value << o.end << YAML::Key << "bottom" << YAML::Value << o.bottom << YAML::Key
          << "top" << YAML::Value << o.top << YAML::EndMap;
      }
      e << YAML::EndSeq;
    }
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
}

void EmitObjects(YAML::Emitter& e, const World& w) {
  e << YAML::Key << "objects" << YAML::Value << YAML::BeginSeq;
  for (const auto& o : w.objects) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << o.name << YAML::Key
      << "kind" << YAML::Value << o.kind << YAML::Key << "position" << YAML::Value;
    EmitVec(e, o.position);
    e << YAML::Key << "yaw_deg" << YAML::Value << o.yaw / kDegToRad << YAML::Key << "size"
      << YAML::Value;
    EmitVec(e, o.size);
    if (o.kind == "table") {
      e << YAML::Key << "top_thickness" << YAML::Value << o.top_thickness << YAML::Key << "leg_size"
        << YAML::Value << o.leg_size << YAML::Key << "leg_inset" << YAML::Value << o.leg_inset;
    }
    e << YAML::Key << "texture" << YAML::Value << o.texture << YAML::EndMap;
  }
  e << YAML::EndSeq;
}

void EmitRamps(YAML::Emitter& e, const World& w) {
  e << YAML::Key << "ramps" << YAML::Value << YAML::BeginSeq;
  for (const auto& r : w.ramps) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << r.name << YAML::Key
      << "from" << YAML::Value;
    EmitVec(e, r.from);
    e << YAML::Key << "to" << YAML::Value;
    EmitVec(e, r.to);
    e << YAML::Key << "width" << YAML::Value << r.width << YAML::Key << "z_from" << YAML::Value
      << r.z_from << YAML::Key << "z_to" << YAML::Value << r.z_to << YAML::Key << "steps"
      << YAML::Value << r.steps << YAML::Key << "texture" << YAML::Value << r.texture
      << YAML::EndMap;
  }
  e << YAML::EndSeq;
}

bool NamesUnique(const std::vector<std::string>& names, std::string* dup) {
  std::set<std::string> seen;
  for (const auto& n : names) {
    if (!seen.insert(n).second) {
      *dup = n;
      return false;
    }
  }
  return true;
}

core::Status CheckTextureRef(const World& w, const std::string& id, const std::string& where) {
  if (id.empty() && w.default_texture.empty()) return core::Status::Ok();
  if (FindTexture(w, id) == nullptr) {
    return core::InvalidArgument(where + " uses unknown texture '" +
                                 (id.empty() ? w.default_texture : id) + "'");
  }
  return core::Status::Ok();
}

}  // namespace

core::StatusOr<World> ParseWorldYaml(const std::string& text, const std::string& source_name,
                                     const std::filesystem::path& base_dir) {
  World w;
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) return core::InvalidArgument(source_name + ": expected a YAML mapping");
    Get(root, "name", &w.name);
    Get(root, "default_texture", &w.default_texture);
    for (const auto& n : root["textures"]) w.textures.push_back(ReadTexture(n));
    for (const auto& n : root["rooms"]) w.rooms.push_back(ReadRoom(n));
    for (const auto& n : root["walls"]) w.walls.push_back(ReadWall(n));
    for (const auto& n : root["objects"]) w.objects.push_back(ReadObject(n));
    for (const auto& n : root["ramps"]) w.ramps.push_back(ReadRamp(n));
  } catch (const YAML::Exception& e) {
    return core::InvalidArgument(source_name + ": " + e.what());
  }
  w.base_dir = base_dir;
  core::Status s = ValidateWorld(w);
  if (!s.ok()) return core::InvalidArgument(source_name + ": " + s.message());
  return w;
}

core::StatusOr<Object> ParseObjectYaml(const std::string& text, const std::string& source_name) {
  try {
    const YAML::Node n = YAML::Load(text);
    if (!n.IsMap()) return core::InvalidArgument(source_name + ": expected an object mapping");
    return ReadObject(n);
  } catch (const YAML::Exception& e) {
    return core::InvalidArgument(source_name + ": " + e.what());
  }
}

core::StatusOr<World> LoadWorldYaml(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::NotFound("cannot open world file " + path.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseWorldYaml(ss.str(), path.string(), path.parent_path());
}

std::string WorldToYaml(const World& world) {
  YAML::Emitter e;
  e.SetDoublePrecision(9);
  e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << world.name << YAML::Key
    << "default_texture" << YAML::Value << world.default_texture;
  EmitTextures(e, world);
  EmitRooms(e, world);
  EmitWalls(e, world);
  EmitObjects(e, world);
  EmitRamps(e, world);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

core::Status WriteWorldYaml(const World& world, const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return core::NotFound("cannot write world file " + path.string());
  out << WorldToYaml(world);
  if (!out) return core::DataLoss("writing world file " + path.string() + " failed");
  return core::Status::Ok();
}

core::Status ValidateWorld(const World& w) {
  std::vector<std::string> ids, rooms, objects;
  for (const auto& t : w.textures) ids.push_back(t.id);
  for (const auto& r : w.rooms) rooms.push_back(r.name);
  for (const auto& o : w.objects) objects.push_back(o.name);
  std::string dup;
  if (!NamesUnique(ids, &dup)) return core::InvalidArgument("texture id '" + dup + "' repeats");
  if (!NamesUnique(rooms, &dup)) return core::InvalidArgument("room name '" + dup + "' repeats");
  if (!NamesUnique(objects, &dup)) {
    return core::InvalidArgument("object name '" + dup + "' repeats");
  }
  for (const auto& t : w.textures) {
    if (!(t.tile_size_m > 0))
      return core::InvalidArgument("texture '" + t.id + "': tile_size_m <= 0");
  }
  EXOMAP_RETURN_IF_ERROR(CheckTextureRef(w, "", "default_texture"));
  for (const auto& r : w.rooms) {
    if (r.floor.size() < 3) {
      return core::InvalidArgument("room '" + r.name + "': floor polygon needs >= 3 points");
    }
    if (r.has_ceiling && !(r.ceiling_z > r.floor_z)) {
      return core::InvalidArgument("room '" + r.name + "': ceiling_z must exceed floor_z");
    }
    EXOMAP_RETURN_IF_ERROR(CheckTextureRef(w, r.floor_texture, "room '" + r.name + "'"));
    EXOMAP_RETURN_IF_ERROR(CheckTextureRef(w, r.ceiling_texture, "room '" + r.name + "'"));
  }
  for (size_t i = 0; i < w.walls.size(); ++i) {
    const Wall& wl = w.walls[i];
    const std::string where = "wall " + std::to_string(i);
    const double len = (wl.to - wl.from).norm();
    if (!(len > 1e-6) || !(wl.height > 0) || !(wl.thickness > 0)) {
      return core::InvalidArgument(where + ": zero length, height or thickness");
    }
    for (const auto& o : wl.openings) {
      if (!(o.start >= 0 && o.end > o.start && o.end <= len + 1e-9 && o.top > o.bottom)) {
        return core::InvalidArgument(where + ": opening [" + std::to_string(o.start) + ", " +
                                     std::to_string(o.end) + "] is not inside the wall");
      }
    }
    EXOMAP_RETURN_IF_ERROR(CheckTextureRef(w, wl.texture, where));
  }
  for (const auto& o : w.objects) {
    if (o.kind != "box" && o.kind != "table" && o.kind != "cylinder") {
      return core::InvalidArgument("object '" + o.name + "': unknown kind '" + o.kind + "'");
    }
    if (!(o.size.minCoeff() > 0)) {
      return core::InvalidArgument("object '" + o.name + "': sizes must be positive");
    }
    if (o.kind == "table" && !(o.top_thickness > 0 && o.top_thickness < o.size.z())) {
      return core::InvalidArgument("object '" + o.name + "': top_thickness not in (0, height)");
    }
    EXOMAP_RETURN_IF_ERROR(CheckTextureRef(w, o.texture, "object '" + o.name + "'"));
  }
  for (const auto& r : w.ramps) {
    if (!((r.to - r.from).norm() > 1e-6) || !(r.width > 0) || r.steps < 0) {
      return core::InvalidArgument("ramp '" + r.name + "': zero length/width or negative steps");
    }
    EXOMAP_RETURN_IF_ERROR(CheckTextureRef(w, r.texture, "ramp '" + r.name + "'"));
  }
  return core::Status::Ok();
}

const Room* RoomAt(const World& world, const Eigen::Vector2d& xy) {
  for (const auto& r : world.rooms) {
    bool inside = false;
    const auto& p = r.floor;
    for (size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
      if ((p[i].y() > xy.y()) != (p[j].y() > xy.y()) &&
          xy.x() < (p[j].x() - p[i].x()) * (xy.y() - p[i].y()) / (p[j].y() - p[i].y()) + p[i].x()) {
        inside = !inside;
      }
    }
    if (inside) return &r;
  }
  return nullptr;
}

const Texture* FindTexture(const World& world, const std::string& id) {
  const std::string& key = id.empty() ? world.default_texture : id;
  for (const auto& t : world.textures) {
    if (t.id == key) return &t;
  }
  return nullptr;
}

}  // namespace exomap::sim
