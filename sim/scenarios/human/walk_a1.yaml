# Area 1 (office): a loop around the desks starting and ending in the hallway.
speed: 1.0
start_time: 0.0
waypoints: [[8.0, 2.0], [8.0, 3.6], [5.5, 3.6], [4.0, 4.2], [1.0, 4.0], [0.8, 2.8], [3.5, 2.8], [3.6, 5.0], [1.0, 5.2], [3.5, 3.5], [6.0, 3.6], [8.0, 3.6]]
