# The real EuRoC V1_01 ground truth as a trajectory walk (for `exomap-sim walk` and
# `render-map`). The trajectory path is relative to this file in the source tree
# (sim/scenarios/euroc/) and holds only for the default real-data folder (EXOMAP_DATA_DIR,
# see docs/benchmarks.md); elsewhere, or with another data folder, use a copy of this file
# that names euroc_groundtruth/V1_01_easy.txt there.
trajectory: ../../../../shared/data/euroc_groundtruth/V1_01_easy.txt
transform: {translation: [0, 0, 0], yaw_deg: 0}
