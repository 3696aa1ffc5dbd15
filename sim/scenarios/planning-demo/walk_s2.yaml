# Session 2: starts in the office, enters the meeting room by its east door, completes it,
# leaves by the west door and walks east along the corridor until the new obstacle, then
# turns back.
speed: 1.0
start_time: 5000.0
waypoints: [[12.0, 3.2], [11.0, 4.95], [8.5, 5.0], [7.5, 2.6], [3.0, 2.4], [1.8, 5.1], [1.05, 2.6], [1.5, 0.9], [4.0, 0.9], [2.0, 0.9]]
