# E5: office 3 and the corridor's east half, overlapping E1 and E4.
speed: 1.0
start_time: 4000.0
waypoints: [[18.0, 6.0], [12.5, 6.0], [12.5, 8.5], [14.0, 9.5], [11.0, 9.6], [12.5, 7.5], [12.5, 6.0], [19.0, 6.0]]
