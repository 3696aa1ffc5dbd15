#pragma once
// A small test world shared by the simulator's tests: a 6 x 5 m room with a door into a
// 3 x 5 m second room, textured walls, a table and a box.

#include <string>

#include "sim/world.h"

namespace exomap::sim::testing {

// YAML text of the test world.
inline std::string TestWorldYaml() {
  return R"(name: test
default_texture: wall
textures:
  - {id: wall, type: noise, color: [200, 180, 150], seed: 1, tile_size_m: 1.5}
  - {id: brick, type: brick, color: [170, 80, 60], seed: 2, tile_size_m: 1.2}
  - {id: poster, type: poster, color: [40, 90, 200], seed: 3, tile_size_m: 1.0}
  - {id: floor, type: checker, color: [150, 150, 160], seed: 4, tile_size_m: 2.0}
rooms:
  - {name: lab, label: lab, floor: [[0, 0], [6, 0], [6, 5], [0, 5]], floor_texture: floor}
  - {name: store, label: storage, floor: [[6, 0], [9, 0], [9, 5], [6, 5]], floor_texture: floor}
walls:
  - {from: [0, 0], to: [9, 0], texture: brick}
  - {from: [9, 0], to: [9, 5], texture: poster}
  - {from: [9, 5], to: [0, 5]}
  - {from: [0, 5], to: [0, 0], texture: poster}
  - {from: [6, 0], to: [6, 5], texture: brick, openings: [{start: 1.5, end: 2.5, top: 2.1}]}
objects:
  - {name: table, kind: table, position: [3, 2.8, 0], size: [1.2, 0.8, 0.75], texture: poster}
  - {name: crate, kind: box, position: [4.5, 1.0, 0], size: [0.5, 0.5, 0.8], texture: brick}
)";
}

// The parsed test world.
inline World TestWorld() { return *ParseWorldYaml(TestWorldYaml(), "test world"); }

}  // namespace exomap::sim::testing
