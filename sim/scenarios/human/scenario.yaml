# human: two areas x two days (paper Section IV): H^{d1}_{a1}, H^{d1}_{a2}, H^{d2}_{a1},
# H^{d2}_{a2}. Same-day sessions see no change; day 2 has object-level changes.
world: world.yaml
sessions:
  - {name: H_d1_a1, walk: walk_a1.yaml, day: 1, area: 1}
  - {name: H_d1_a2, walk: walk_a2.yaml, day: 1, area: 2}
  - {name: H_d2_a1, walk: walk_a1_d2.yaml, changes: day2_changes.yaml, day: 2, area: 1}
  - {name: H_d2_a2, walk: walk_a2_d2.yaml, day: 2, area: 2}
options: {width: 640, height: 480, keyframe_distance: 0.4}
