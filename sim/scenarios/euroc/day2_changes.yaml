# Between the V1 day and the V2 day: object-level changes in the room.
changes:
  - {op: move, name: mattress_1, position: [-2.0, -1.0, 0.0], yaw_deg: 30}
  - {op: remove, name: crate_b}
  - {op: add, object: {name: crate_c, kind: box, position: [0.5, 2.0, 0.0], yaw_deg: 40,
                       size: [0.7, 0.5, 0.4], texture: crate_wood}}
  - {op: move, name: table_1, position: [2.9, 2.5, 0.0]}
  - {op: add, object: {name: box_stack_2, kind: box, position: [-4.4, 1.8, 0.0],
                       size: [0.6, 0.6, 1.5], texture: board}}
