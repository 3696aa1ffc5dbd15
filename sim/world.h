#pragma once
// The simulator's world model: rooms, walls with door openings, furniture, steps and ramps,
// and the surface textures, with its YAML file format (docs/simulator.md, "World file").
//
// Frame: the world frame is metric, z up, the floor of the ground storey at z = 0.
// Angles in the struct are radians; in the YAML file they are degrees (`yaw_deg`).
// This header is stable: it is only ever extended by adding fields.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/common/status.h"

namespace exomap::sim {

// How a surface looks. Procedural types are generated from `seed`; "photo" loads `image`.
struct Texture {
  std::string id;                        // referenced by surfaces; unique in a world
  std::string type = "noise";            // "noise", "brick", "poster", "checker", "plain", "photo"
  Eigen::Vector3d color{180, 180, 180};  // base colour, RGB 0..255
  uint32_t seed = 0;                     // procedural pattern seed
  double tile_size_m = 1.0;              // metres covered by one tile (texture.h varies tiles)
  std::string image;                     // "photo": image path, relative to the world file's folder
};

// A floor area with a place label; its floor and ceiling are surfaces unless disabled.
struct Room {
  std::string name;                    // unique in a world, e.g. "meeting"
  std::string label;                   // place label given to vertices standing here
  std::vector<Eigen::Vector2d> floor;  // simple polygon (x, y), either orientation
  double floor_z = 0.0;                // floor height, metres
  double ceiling_z = 2.6;              // ceiling height, metres
  bool has_floor = true;               // false: label-only area (no floor surface)
  bool has_ceiling = true;             // false: open to the sky
  std::string floor_texture;           // texture id; empty = world default
  std::string ceiling_texture;         // texture id; empty = world default
};

// A gap in a wall, measured along the wall from its `from` end.
struct Opening {
  double start = 0.0;   // metres from `from` along the wall
  double end = 0.9;     // metres from `from`, > start
  double bottom = 0.0;  // metres above the wall's base (0 = door, > 0 = window)
  double top = 2.1;     // metres above the wall's base
};

// A straight wall slab centred on the segment from..to.
struct Wall {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  Eigen::Vector2d to = Eigen::Vector2d::Zero();
  double base_z = 0.0;     // bottom of the wall
  double height = 2.6;     // metres above base_z
  double thickness = 0.1;  // metres, centred on the segment
  std::vector<Opening> openings;
  std::string texture;  // texture id of both faces; empty = world default
};

// Furniture or an obstacle. Kinds: "box" (solid block), "table" (top of top_thickness
// on four legs, so the top overhangs free floor), "cylinder" (upright, diameter size.x).
struct Object {
  std::string name;          // unique in a world; change lists refer to it
  std::string kind = "box";  // "box", "table" or "cylinder"
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centre of the footprint; z = bottom
  double yaw = 0.0;                                    // radians about z
  Eigen::Vector3d size{0.5, 0.5, 0.5};  // extents x, y, z in the object's frame, metres
  double top_thickness = 0.04;          // table: thickness of the top
  double leg_size = 0.05;               // table: side of the square legs
  double leg_inset = 0.05;              // table: distance of the legs from the top's edge
  std::string texture;                  // texture id; empty = world default
};

// A ramp (steps == 0) or a staircase of `steps` equal steps, running along from..to.
struct Ramp {
  std::string name;
  Eigen::Vector2d from = Eigen::Vector2d::Zero();  // centre of the bottom edge
  Eigen::Vector2d to = Eigen::Vector2d::Zero();    // centre of the top edge
  double width = 1.0;                              // metres across
  double z_from = 0.0;                             // surface height at `from`
  double z_to = 0.15;                              // surface height at `to`
  int steps = 0;        // 0 = smooth ramp; n > 0 = n steps (1 = a single step)
  std::string texture;  // texture id; empty = world default
};

// A whole world.
struct World {
  std::string name;
  std::string default_texture;  // used by surfaces with an empty texture id
  std::vector<Texture> textures;
  std::vector<Room> rooms;  // for labels, the first room containing a point wins
  std::vector<Wall> walls;
  std::vector<Object> objects;
  std::vector<Ramp> ramps;
  std::filesystem::path base_dir;  // folder of the world file (for photo textures); not written
};

// Reads a world file; errors name the file and the offending entry.
core::StatusOr<World> LoadWorldYaml(const std::filesystem::path& path);

// Parses world YAML text; `source_name` is used in error messages, `base_dir` is stored.
core::StatusOr<World> ParseWorldYaml(const std::string& text, const std::string& source_name,
                                     const std::filesystem::path& base_dir = {});

// Parses one object mapping as in a world file's `objects` list (texture ids unchecked).
core::StatusOr<Object> ParseObjectYaml(const std::string& text, const std::string& source_name);

// Returns the YAML text of a world; ParseWorldYaml of it gives the same world back.
std::string WorldToYaml(const World& world);

// Writes a world file (WorldToYaml) to `path`.
core::Status WriteWorldYaml(const World& world, const std::filesystem::path& path);

// Checks references and sizes: unique names/ids, known textures, polygons with >= 3 points,
// positive sizes, openings inside their wall. Returns the first problem found.
core::Status ValidateWorld(const World& world);

// Returns the room containing (x, y) (first match in list order), or nullptr.
const Room* RoomAt(const World& world, const Eigen::Vector2d& xy);

// Returns the texture with this id (or the default texture for an empty id), or nullptr.
const Texture* FindTexture(const World& world, const std::string& id);

}  // namespace exomap::sim
