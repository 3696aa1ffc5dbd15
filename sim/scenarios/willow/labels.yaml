# Place labels for the Willow Garage occupancy map (worlds/willow/willow-full-0.05.pgm of
# the real-data folder, EXOMAP_DATA_DIR, see docs/benchmarks.md, imported with resolution
# 0.05, origin [0, 0] = lower-left corner, --occupied 0.4: this map's walls are grey, many
# of them lighter than ROS's 0.65).
# Each entry is a labelled rectangle in metres: {label, name, min: [x, y], max: [x, y]}.
# Drawn by eye on the map; the first rectangle containing a point gives its label.
rooms:
  - {label: corridor, name: corridor_south, min: [20.5, 5.9], max: [33.5, 7.3]}
  - {label: corridor, name: corridor_middle, min: [10.5, 17.0], max: [34.0, 18.8]}
  - {label: corridor, name: corridor_north, min: [9.0, 38.5], max: [23.0, 40.2]}
  - {label: meeting_room, name: meeting_room, min: [9.5, 25.0], max: [19.5, 30.0]}
  - {label: lab, name: lab, min: [36.5, 9.5], max: [49.5, 19.5]}
  - {label: lobby, name: lobby, min: [1.5, 9.5], max: [14.5, 16.0]}
  - {label: office, name: office_a, min: [15.0, 20.0], max: [19.5, 24.5]}
  - {label: kitchen, name: kitchen, min: [36.0, 24.0], max: [46.0, 30.0]}
