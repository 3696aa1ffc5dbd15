# human: two areas of one floor joined by a hallway. Area 1 is an office (x 0..7), area 2
# a kitchen and lounge (x 9..16); the hallway (x 7..9) has doors into both.
name: human
default_texture: wall_beige
textures:
  - {id: wall_beige, type: noise, color: [205, 190, 165], seed: 31, tile_size_m: 1.6}
  - {id: wall_green, type: noise, color: [140, 180, 140], seed: 32, tile_size_m: 1.4}
  - {id: brick, type: brick, color: [160, 90, 70], seed: 33, tile_size_m: 1.2}
  - {id: plain_white, type: plain, color: [225, 225, 222], seed: 34, tile_size_m: 2.0}
  - {id: poster_a, type: poster, color: [30, 90, 190], seed: 35, tile_size_m: 0.9}
  - {id: poster_b, type: poster, color: [200, 120, 30], seed: 36, tile_size_m: 0.8}
  - {id: carpet, type: noise, color: [100, 90, 110], seed: 37, tile_size_m: 1.0}
  - {id: tiles, type: checker, color: [175, 170, 160], seed: 38, tile_size_m: 2.4}
  - {id: ceiling, type: noise, color: [225, 225, 220], seed: 39, tile_size_m: 2.0}
  - {id: wood, type: noise, color: [150, 105, 60], seed: 40, tile_size_m: 0.8}
  - {id: metal, type: checker, color: [120, 120, 130], seed: 41, tile_size_m: 0.6}
rooms:
  - {name: office, label: office, floor: [[0, 0], [7, 0], [7, 8], [0, 8]], floor_texture: carpet, ceiling_texture: ceiling}
  - {name: hallway, label: hallway, floor: [[7, 0], [9, 0], [9, 8], [7, 8]], floor_texture: tiles, ceiling_texture: ceiling}
  - {name: kitchen, label: kitchen, floor: [[9, 0], [16, 0], [16, 8], [9, 8]], floor_texture: tiles, ceiling_texture: ceiling}
walls:
  - {from: [0, 0], to: [16, 0], texture: brick}
  - {from: [16, 0], to: [16, 8], texture: wall_green}
  - {from: [16, 8], to: [0, 8], texture: wall_beige}
  - {from: [0, 8], to: [0, 0], texture: wall_beige}
  - {from: [7, 0], to: [7, 8], texture: plain_white, openings: [{start: 3.0, end: 4.2, top: 2.1}]}
  - {from: [9, 0], to: [9, 8], texture: wall_green, openings: [{start: 3.6, end: 4.8, top: 2.1}]}
objects:
  - {name: desk1, kind: table, position: [2.0, 1.5, 0], size: [1.6, 0.8, 0.74], texture: wood}
  - {name: desk2, kind: table, position: [2.0, 6.5, 0], size: [1.6, 0.8, 0.74], texture: wood}
  - {name: desk3, kind: table, position: [5.2, 6.5, 0], size: [1.6, 0.8, 0.74], texture: wood}
  - {name: shelf, kind: box, position: [6.6, 1.4, 0], size: [0.5, 1.6, 1.8], texture: metal}
  - {name: chair1, kind: box, position: [2.0, 2.3, 0], size: [0.45, 0.45, 0.9], texture: metal}
  - {name: chair2, kind: box, position: [5.2, 5.7, 0], size: [0.45, 0.45, 0.9], texture: metal}
  - {name: printer, kind: box, position: [4.5, 0.5, 0], size: [0.7, 0.5, 1.0], texture: poster_b}
  - {name: office_poster, kind: box, position: [3.5, 7.94, 1.0], size: [1.2, 0.02, 0.9], texture: poster_a}
  - {name: kitchen_counter, kind: box, position: [12.5, 0.4, 0], size: [3.0, 0.6, 0.9], texture: wood}
  - {name: fridge, kind: box, position: [15.5, 1.2, 0], size: [0.7, 0.7, 1.8], texture: metal}
  - {name: dining_table, kind: table, position: [12.0, 4.0, 0], size: [1.8, 1.0, 0.75], texture: wood}
  - {name: sofa, kind: box, position: [13.5, 7.3, 0], size: [2.2, 0.8, 0.8], texture: carpet}
  - {name: lounge_table, kind: table, position: [13.5, 6.0, 0], size: [1.0, 0.6, 0.45], texture: poster_b}
  - {name: plant, kind: cylinder, position: [15.4, 4.0, 0], size: [0.45, 0.45, 1.2], texture: wall_green}
  - {name: kitchen_poster, kind: box, position: [11.0, 7.94, 1.1], size: [1.0, 0.02, 0.8], texture: poster_b}
ramps: []
