# Before session 2: a new obstacle blocks the corridor half way.
changes:
  - {op: add, object: {name: corridor_obstacle, kind: box, position: [5.0, 0.9, 0], size: [0.6, 1.75, 1.0], texture: wood}}
