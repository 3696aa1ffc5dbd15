# E2: offices 1 and 2 from the corridor, overlapping E1's corridor west half.
speed: 1.0
start_time: 1000.0
waypoints: [[8.0, 6.0], [2.5, 6.0], [2.5, 9.0], [3.0, 9.6], [1.0, 9.6], [2.5, 7.5], [2.5, 6.0], [7.5, 6.0], [7.5, 9.0], [9.0, 9.4], [6.0, 9.4], [7.5, 6.2]]
