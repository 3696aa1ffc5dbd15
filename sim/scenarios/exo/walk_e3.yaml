# E3: the lab, entered from the corridor, round the benches.
speed: 1.0
start_time: 2000.0
waypoints: [[5.0, 6.0], [3.7, 6.0], [3.7, 4.2], [1.0, 2.8], [6.0, 2.7], [10.5, 2.8], [10.5, 0.6], [6.0, 0.6], [9.7, 3.0], [9.7, 6.0], [6.0, 6.0]]
