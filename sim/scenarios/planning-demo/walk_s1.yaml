# Session 1: from the corridor's west end into the meeting room (west half only), back out,
# along the corridor into the office.
speed: 1.0
start_time: 100.0
waypoints: [[1.0, 0.9], [1.05, 2.4], [2.4, 3.2], [2.2, 5.0], [1.2, 4.6], [1.05, 2.2], [1.6, 0.9], [9.0, 0.9], [11.0, 0.9], [12.2, 2.6], [11.2, 3.6]]
