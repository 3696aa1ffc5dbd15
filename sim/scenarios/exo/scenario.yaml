# exo: five sessions, each covering a different part of a mixed office/lab floor, with
# overlaps between them (corridor halves, the lab/workshop door).
world: world.yaml
sessions:
  - {name: E1, walk: walk_e1.yaml, day: 1, area: 1}
  - {name: E2, walk: walk_e2.yaml, day: 1, area: 2}
  - {name: E3, walk: walk_e3.yaml, day: 1, area: 3}
  - {name: E4, walk: walk_e4.yaml, day: 1, area: 4}
  - {name: E5, walk: walk_e5.yaml, day: 1, area: 5}
options: {width: 640, height: 480, keyframe_distance: 0.4}
