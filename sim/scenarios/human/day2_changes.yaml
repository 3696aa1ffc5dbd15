# Day 2: object-level changes in both areas (moved, added, removed).
changes:
  - {op: move, name: desk3, position: [4.6, 5.9, 0], yaw_deg: 90}
  - {op: remove, name: chair2}
  - {op: add, object: {name: boxes, kind: box, position: [5.0, 2.6, 0], size: [0.6, 0.6, 0.7], texture: poster_a}}
  - {op: move, name: dining_table, position: [12.6, 3.6, 0], yaw_deg: 30}
  - {op: remove, name: plant}
  - {op: add, object: {name: trolley, kind: box, position: [15.2, 3.0, 0], size: [0.5, 0.8, 1.0], texture: metal}}
