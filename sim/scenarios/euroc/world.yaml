# The EuRoC MAV motion-capture ("Vicon") room, furnished for the six V1/V2 sequences.
# World frame = the Vicon frame of euroc_groundtruth/ in the real-data folder (z up, floor at 0).
# The real trajectories stay within x -3.8 .. 2.3 m, y -2.5 .. 3.5 m, z 0.6 .. 2.9 m;
# furniture inside that area is low (mattresses, crates), tall things stand outside it.
name: euroc_vicon_room
default_texture: wall_noise
textures:
  - {id: wall_noise, type: noise, color: [170, 170, 165], seed: 101, tile_size_m: 1.5}
  - {id: wall_posters, type: poster, color: [200, 200, 200], seed: 102, tile_size_m: 2.0}
  - {id: wall_brick, type: brick, color: [150, 80, 60], seed: 103, tile_size_m: 1.0}
  - {id: wall_plain, type: plain, color: [215, 215, 210], seed: 104, tile_size_m: 1.0}
  - {id: floor_checker, type: checker, color: [90, 90, 95], seed: 105, tile_size_m: 0.8}
  - {id: ceiling, type: noise, color: [225, 225, 225], seed: 106, tile_size_m: 3.0}
  - {id: mattress_blue, type: noise, color: [160, 90, 40], seed: 107, tile_size_m: 0.5}
  - {id: mattress_grey, type: noise, color: [110, 110, 110], seed: 108, tile_size_m: 0.5}
  - {id: crate_wood, type: brick, color: [70, 120, 170], seed: 109, tile_size_m: 0.4}
  - {id: board, type: poster, color: [230, 230, 230], seed: 110, tile_size_m: 1.0}
rooms:
  - name: vicon_room
    label: vicon_room
    floor: [[-5.0, -3.7], [3.5, -3.7], [3.5, 4.7], [-5.0, 4.7]]
    floor_z: 0.0
    ceiling_z: 4.0
    floor_texture: floor_checker
    ceiling_texture: ceiling
walls:
  - {from: [-5.0, -3.7], to: [3.5, -3.7], height: 4.0, thickness: 0.2, texture: wall_posters,
     openings: [{start: 7.0, end: 8.0, bottom: 0.0, top: 2.1}]}
  - {from: [3.5, -3.7], to: [3.5, 4.7], height: 4.0, thickness: 0.2, texture: wall_brick}
  - {from: [3.5, 4.7], to: [-5.0, 4.7], height: 4.0, thickness: 0.2, texture: wall_posters}
  - {from: [-5.0, 4.7], to: [-5.0, -3.7], height: 4.0, thickness: 0.2, texture: wall_plain}
objects:
  - {name: mattress_1, kind: box, position: [-1.0, 0.5, 0.0], yaw_deg: 0, size: [2.0, 1.4, 0.25],
     texture: mattress_blue}
  - {name: mattress_2, kind: box, position: [0.8, -1.0, 0.0], yaw_deg: 10, size: [1.9, 1.2, 0.3],
     texture: mattress_grey}
  - {name: crate_a, kind: box, position: [-2.5, 2.5, 0.0], yaw_deg: 20, size: [0.6, 0.6, 0.5],
     texture: crate_wood}
  - {name: crate_b, kind: box, position: [1.5, 2.8, 0.0], yaw_deg: -15, size: [0.5, 0.8, 0.45],
     texture: crate_wood}
  - {name: table_1, kind: table, position: [2.9, 0.0, 0.0], yaw_deg: 90, size: [1.6, 0.8, 0.75],
     texture: crate_wood}
  - {name: shelf, kind: box, position: [-4.5, 0.0, 0.0], yaw_deg: 0, size: [0.5, 2.0, 1.8],
     texture: board}
  - {name: pillar, kind: cylinder, position: [-4.3, 3.9, 0.0], size: [0.4, 0.4, 4.0],
     texture: wall_noise}
  - {name: tripod_case, kind: box, position: [3.0, 3.9, 0.0], yaw_deg: 0, size: [0.6, 0.6, 2.0],
     texture: board}
  - {name: box_stack, kind: box, position: [-4.3, -3.0, 0.0], yaw_deg: 0, size: [0.8, 0.8, 1.2],
     texture: crate_wood}
