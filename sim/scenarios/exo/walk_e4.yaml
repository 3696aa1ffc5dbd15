# E4: lab to workshop over the step, round the workshop, out by the ramp to the corridor.
speed: 1.0
start_time: 3000.0
waypoints: [[9.0, 2.8], [11.0, 2.6], [13.5, 2.6], [14.0, 3.8], [18.0, 2.6], [17.0, 3.5], [16.7, 4.6], [16.7, 6.0], [12.0, 6.0]]
