# planning-demo (paper Section IV-D): a meeting room, a corridor and an office on one floor.
# Corridor x 0..10, y 0..1.8; meeting room x 0..10, y 1.8..6 (door to the corridor at its
# west end, door to the office at its east end); office x 10..14, y 0..6 (doors to the
# corridor and to the meeting room). The meeting room is the longer route corridor -> office.
name: planning-demo
default_texture: wall_beige
textures:
  - {id: wall_beige, type: noise, color: [205, 190, 165], seed: 11, tile_size_m: 1.6}
  - {id: wall_blue, type: noise, color: [120, 150, 200], seed: 12, tile_size_m: 1.4}
  - {id: brick, type: brick, color: [165, 85, 60], seed: 13, tile_size_m: 1.2}
  - {id: plain_grey, type: plain, color: [200, 200, 198], seed: 14, tile_size_m: 2.0}
  - {id: poster_a, type: poster, color: [30, 90, 190], seed: 15, tile_size_m: 0.9}
  - {id: poster_b, type: poster, color: [190, 40, 40], seed: 16, tile_size_m: 0.8}
  - {id: carpet, type: noise, color: [90, 100, 110], seed: 17, tile_size_m: 1.0}
  - {id: tiles, type: checker, color: [170, 165, 150], seed: 18, tile_size_m: 2.4}
  - {id: ceiling, type: noise, color: [225, 225, 220], seed: 19, tile_size_m: 2.0}
  - {id: wood, type: noise, color: [150, 105, 60], seed: 20, tile_size_m: 0.8}
  - {id: metal, type: checker, color: [120, 120, 130], seed: 21, tile_size_m: 0.6}
rooms:
  - {name: corridor, label: corridor, floor: [[0, 0], [10, 0], [10, 1.8], [0, 1.8]], ceiling_z: 2.6, floor_texture: tiles, ceiling_texture: ceiling}
  - {name: meeting, label: meeting_room, floor: [[0, 1.8], [10, 1.8], [10, 6], [0, 6]], ceiling_z: 2.6, floor_texture: carpet, ceiling_texture: ceiling}
  - {name: office, label: office, floor: [[10, 0], [14, 0], [14, 6], [10, 6]], ceiling_z: 2.6, floor_texture: tiles, ceiling_texture: ceiling}
walls:
  - {from: [0, 0], to: [10, 0], height: 2.6, texture: brick}
  - {from: [10, 0], to: [14, 0], height: 2.6, texture: wall_blue}
  - {from: [14, 0], to: [14, 6], height: 2.6, texture: wall_blue}
  - {from: [14, 6], to: [10, 6], height: 2.6, texture: wall_blue}
  - {from: [10, 6], to: [0, 6], height: 2.6, texture: wall_beige}
  - {from: [0, 6], to: [0, 0], height: 2.6, texture: wall_beige}
  - {from: [0, 1.8], to: [10, 1.8], height: 2.6, texture: plain_grey, openings: [{start: 0.6, end: 1.5, top: 2.1}]}
  - {from: [10, 0], to: [10, 6], height: 2.6, texture: wall_beige, openings: [{start: 0.45, end: 1.35, top: 2.1}, {start: 4.5, end: 5.4, top: 2.1}]}
objects:
  # posters on the plain corridor wall (thin boxes)
  - {name: poster1, kind: box, position: [3.0, 1.74, 0.9], size: [0.9, 0.02, 1.1], texture: poster_a}
  - {name: poster2, kind: box, position: [6.5, 1.74, 0.9], size: [1.0, 0.02, 1.0], texture: poster_b}
  - {name: poster3, kind: box, position: [8.8, 1.74, 1.0], size: [0.7, 0.02, 0.9], texture: poster_a}
  # meeting room
  - {name: meeting_table, kind: table, position: [5.0, 3.9, 0], size: [3.6, 1.2, 0.75], texture: wood}
  - {name: chair1, kind: box, position: [3.8, 3.1, 0], size: [0.45, 0.45, 0.9], texture: metal}
  - {name: chair2, kind: box, position: [5.6, 3.1, 0], size: [0.45, 0.45, 0.9], texture: metal}
  - {name: chair3, kind: box, position: [4.4, 4.9, 0], size: [0.45, 0.45, 0.9], texture: metal}
  - {name: whiteboard, kind: box, position: [5.0, 5.93, 0.8], size: [2.0, 0.04, 1.2], texture: poster_b}
  - {name: plant, kind: cylinder, position: [9.3, 2.4, 0], size: [0.4, 0.4, 1.1], texture: wall_blue}
  # office
  - {name: desk1, kind: table, position: [12.8, 1.0, 0], size: [1.6, 0.8, 0.74], texture: wood}
  - {name: desk2, kind: table, position: [12.8, 5.0, 0], size: [1.6, 0.8, 0.74], texture: wood}
  - {name: cabinet, kind: box, position: [13.6, 3.0, 0], size: [0.5, 1.2, 1.6], texture: metal}
  - {name: bin, kind: cylinder, position: [10.6, 2.6, 0], size: [0.35, 0.35, 0.5], texture: brick}
  - {name: office_poster, kind: box, position: [11.5, 5.94, 1.0], size: [1.0, 0.02, 0.8], texture: poster_a}
ramps: []
