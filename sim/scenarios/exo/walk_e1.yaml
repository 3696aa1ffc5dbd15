# E1: the corridor west to east, then into the kitchen.
speed: 1.0
start_time: 0.0
waypoints: [[1.0, 6.0], [10.0, 6.0], [17.5, 6.0], [17.5, 8.2], [16.0, 10.0], [19.0, 10.0]]
