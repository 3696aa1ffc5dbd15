# exo: a mixed office/lab floor. A corridor (y 5..7) runs the whole width; four offices to
# its north, a lab (x 0..12) and a workshop (x 12..20) to its south; the workshop has a
# 15 cm step up (a ramp beside it).
name: exo
default_texture: wall_beige
textures:
  - {id: wall_beige, type: noise, color: [205, 190, 165], seed: 51, tile_size_m: 1.6}
  - {id: wall_blue, type: noise, color: [120, 150, 200], seed: 52, tile_size_m: 1.4}
  - {id: brick, type: brick, color: [165, 85, 60], seed: 53, tile_size_m: 1.2}
  - {id: plain_grey, type: plain, color: [200, 200, 198], seed: 54, tile_size_m: 2.0}
  - {id: poster_a, type: poster, color: [30, 90, 190], seed: 55, tile_size_m: 0.9}
  - {id: poster_b, type: poster, color: [190, 40, 40], seed: 56, tile_size_m: 0.8}
  - {id: carpet, type: noise, color: [90, 100, 110], seed: 57, tile_size_m: 1.0}
  - {id: tiles, type: checker, color: [170, 165, 150], seed: 58, tile_size_m: 2.4}
  - {id: ceiling, type: noise, color: [225, 225, 220], seed: 59, tile_size_m: 2.0}
  - {id: wood, type: noise, color: [150, 105, 60], seed: 60, tile_size_m: 0.8}
  - {id: metal, type: checker, color: [120, 120, 130], seed: 61, tile_size_m: 0.6}
  - {id: concrete, type: noise, color: [150, 150, 150], seed: 62, tile_size_m: 1.2}
rooms:
  - {name: corridor, label: corridor, floor: [[0, 5], [20, 5], [20, 7], [0, 7]], floor_texture: tiles, ceiling_texture: ceiling}
  - {name: office1, label: office, floor: [[0, 7], [5, 7], [5, 12], [0, 12]], floor_texture: carpet, ceiling_texture: ceiling}
  - {name: office2, label: office, floor: [[5, 7], [10, 7], [10, 12], [5, 12]], floor_texture: carpet, ceiling_texture: ceiling}
  - {name: office3, label: office, floor: [[10, 7], [15, 7], [15, 12], [10, 12]], floor_texture: carpet, ceiling_texture: ceiling}
  - {name: kitchen, label: kitchen, floor: [[15, 7], [20, 7], [20, 12], [15, 12]], floor_texture: tiles, ceiling_texture: ceiling}
  - {name: lab, label: lab, floor: [[0, 0], [12, 0], [12, 5], [0, 5]], floor_texture: concrete, ceiling_texture: ceiling, ceiling_z: 3.0}
  - {name: workshop, label: workshop, floor: [[12, 0], [20, 0], [20, 5], [12, 5]], floor_z: 0.15, floor_texture: concrete, ceiling_texture: ceiling, ceiling_z: 3.0}
walls:
  - {from: [0, 0], to: [20, 0], height: 3.0, texture: brick}
  - {from: [20, 0], to: [20, 12], height: 3.0, texture: wall_blue}
  - {from: [20, 12], to: [0, 12], texture: wall_beige}
  - {from: [0, 12], to: [0, 0], height: 3.0, texture: wall_beige}
  - {from: [0, 7], to: [20, 7], texture: plain_grey, openings: [{start: 2.0, end: 3.0, top: 2.1}, {start: 7.0, end: 8.0, top: 2.1}, {start: 12.0, end: 13.0, top: 2.1}, {start: 17.0, end: 18.0, top: 2.1}]}
  - {from: [0, 5], to: [20, 5], height: 3.0, texture: wall_blue, openings: [{start: 3.0, end: 4.4, top: 2.2}, {start: 9.0, end: 10.4, top: 2.2}, {start: 16.0, end: 17.4, top: 2.2}]}
  - {from: [5, 7], to: [5, 12], texture: wall_beige}
  - {from: [10, 7], to: [10, 12], texture: wall_blue}
  - {from: [15, 7], to: [15, 12], texture: wall_beige}
  - {from: [12, 0], to: [12, 5], height: 3.0, texture: brick, openings: [{start: 2.0, end: 3.2, top: 2.2}]}
objects:
  - {name: corridor_poster1, kind: box, position: [5.5, 6.94, 1.0], size: [1.0, 0.02, 0.8], texture: poster_a}
  - {name: corridor_poster2, kind: box, position: [14.5, 6.94, 1.0], size: [1.0, 0.02, 0.8], texture: poster_b}
  - {name: o1_desk, kind: table, position: [2.0, 10.8, 0], size: [1.6, 0.8, 0.74], texture: wood}
  - {name: o1_shelf, kind: box, position: [4.5, 9.0, 0], size: [0.5, 1.4, 1.8], texture: metal}
  - {name: o2_desk, kind: table, position: [7.5, 10.8, 0], size: [1.6, 0.8, 0.74], texture: wood}
  - {name: o2_chair, kind: box, position: [7.5, 10.0, 0], size: [0.45, 0.45, 0.9], texture: metal}
  - {name: o3_desk, kind: table, position: [12.5, 10.8, 0], size: [1.6, 0.8, 0.74], texture: wood}
  - {name: o3_poster, kind: box, position: [12.5, 11.94, 1.1], size: [1.0, 0.02, 0.8], texture: poster_a}
  - {name: k_counter, kind: box, position: [17.5, 11.6, 0], size: [3.0, 0.6, 0.9], texture: wood}
  - {name: k_table, kind: table, position: [17.5, 9.3, 0], size: [1.2, 0.8, 0.75], texture: poster_b}
  - {name: lab_bench1, kind: table, position: [3.0, 1.5, 0], size: [3.0, 0.9, 0.9], texture: metal}
  - {name: lab_bench2, kind: table, position: [8.5, 1.5, 0], size: [3.0, 0.9, 0.9], texture: metal}
  - {name: lab_rack, kind: box, position: [6.0, 3.6, 0], size: [1.8, 0.6, 1.9], texture: poster_b}
  - {name: lab_tank, kind: cylinder, position: [11.2, 4.2, 0], size: [0.6, 0.6, 1.4], texture: metal}
  - {name: ws_machine, kind: box, position: [16.0, 1.5, 0.15], size: [1.5, 1.0, 1.3], texture: metal}
  - {name: ws_crate1, kind: box, position: [19.0, 3.8, 0.15], size: [0.8, 0.8, 0.8], texture: wood}
  - {name: ws_table, kind: table, position: [18.5, 1.0, 0.15], size: [1.4, 0.8, 0.9], texture: wood}
ramps:
  # The workshop floor is 15 cm up: a step at its door from the lab, and a ramp from the corridor.
  - {name: ws_step, from: [11.8, 2.6], to: [12.4, 2.6], width: 1.2, z_from: 0, z_to: 0.15, steps: 1, texture: concrete}
  - {name: ws_ramp, from: [16.7, 5.3], to: [16.7, 4.0], width: 1.4, z_from: 0, z_to: 0.15, steps: 0, texture: concrete}
