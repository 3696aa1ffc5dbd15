# Area 2 (kitchen and lounge): in from the hallway, round the dining table and the lounge.
speed: 1.0
start_time: 600.0
waypoints: [[8.0, 5.0], [8.0, 4.2], [10.2, 4.2], [10.4, 1.6], [14.0, 1.6], [14.5, 4.0], [14.6, 5.2], [11.5, 5.6], [10.2, 4.6], [10.2, 2.0], [12.0, 2.4]]
