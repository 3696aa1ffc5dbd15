# Session 3: the obstacle is gone; re-walk the corridor from its west end into the office.
speed: 1.0
start_time: 90000.0
waypoints: [[1.0, 0.9], [9.0, 0.9], [11.0, 0.9], [12.0, 2.8]]
