# planning-demo: three sessions on one floor (paper Section IV-D). Small on purpose: the
# quickstart and CI run it.
world: world.yaml
sessions:
  - {name: s1, walk: walk_s1.yaml, day: 1, area: 1}
  - {name: s2, walk: walk_s2.yaml, changes: s2_changes.yaml, day: 1, area: 1}
  - {name: s3, walk: walk_s3.yaml, changes: s3_changes.yaml, day: 2, area: 1}
# start in the corridor's west end, goal in the office (world frame, yaw in degrees);
# scenario.json gives them in the first session's map frame.
query: {start: [1.0, 0.9, 0], goal: [12.5, 2.5, 0]}
options: {width: 640, height: 480, keyframe_distance: 0.6}
