# The `euroc` scenario (exomap-sim scenario euroc --data DIR): the six EuRoC V1/V2 flights
# walked as six sessions in one room. V1 is day 1, V2 day 2 (day2_changes.yaml applies
# before V2_01). Paths are relative to the data folder (--data; default the real-data
# folder EXOMAP_DATA_DIR, see docs/benchmarks.md): the real ground truth is the true base
# (IMU) trajectory; the real drifting estimate's relative motion between keyframe times
# gives the odometry edges and T_m_b.
world: world.yaml
sessions:
  - {name: V1_01, groundtruth: euroc_groundtruth/V1_01_easy.txt,
     estimate: euroc_estimates/vislam_V1_01_run0.txt, day: 1, area: 1}
  - {name: V1_02, groundtruth: euroc_groundtruth/V1_02_medium.txt,
     estimate: euroc_estimates/vislam_V1_02_run0.txt, day: 1, area: 1}
  - {name: V1_03, groundtruth: euroc_groundtruth/V1_03_difficult.txt,
     estimate: euroc_estimates/vislam_V1_03_run0.txt, day: 1, area: 1}
  - {name: V2_01, groundtruth: euroc_groundtruth/V2_01_easy.txt,
     estimate: euroc_estimates/vinsmono_V2_01.txt, changes: day2_changes.yaml, day: 2, area: 1}
  - {name: V2_02, groundtruth: euroc_groundtruth/V2_02_medium.txt,
     estimate: euroc_estimates/vinsmono_V2_02.txt, day: 2, area: 1}
  - {name: V2_03, groundtruth: euroc_groundtruth/V2_03_difficult.txt,
     estimate: euroc_estimates/vinsmono_V2_03.txt, day: 2, area: 1}
options:
  width: 640
  height: 480
  keyframe_distance: 0.3     # metres
  keyframe_angle_deg: 15     # full rotation angle (a flying camera has no heading rule)
  max_keyframes: 150         # per session: the thresholds grow until the session fits
