# Before session 3: the obstacle is gone again.
changes:
  - {op: remove, name: corridor_obstacle}
