# Place labels for the TurtleBot3 house (worlds/turtlebot3_house/worlds/turtlebot3_house.world
# of the real-data folder, EXOMAP_DATA_DIR, see docs/benchmarks.md, imported as is: the
# world frame is the SDF world frame).
# Labelled rectangles {label, name, min: [x, y], max: [x, y]}, read off the wall poses.
rooms:
  - {label: living_room, name: living_room, min: [2.4, -0.1], max: [7.4, 5.2]}
  - {label: kitchen, name: kitchen, min: [4.95, -5.2], max: [7.4, -0.25]}
  - {label: study, name: study, min: [0.05, 1.0], max: [2.2, 5.2]}
  - {label: dining_room, name: dining_room, min: [-5.05, 1.0], max: [-0.1, 5.2]}
  - {label: bedroom, name: bedroom_north, min: [-7.4, 1.0], max: [-5.25, 5.2]}
  - {label: bedroom, name: bedroom_south, min: [-7.4, -3.85], max: [-5.25, 0.85]}
  - {label: hall, name: hall, min: [-5.05, -3.9], max: [4.8, -0.25]}
