# Area 1 (office) on day 2: a similar loop, walked the other way round. It ends with a
# detour into the space where chair2 stood, facing the desks that changed (desk3 moved,
# chair2 removed): without it this walk never looked at them (none of their surfaces fell
# in a voxel it observed), so their changes could not be detected from it.
speed: 1.0
start_time: 86400.0
waypoints: [[8.0, 5.0], [8.0, 3.6], [6.0, 3.6], [3.6, 3.4], [3.6, 5.0], [1.0, 5.2], [0.8, 2.8], [3.5, 2.8], [5.5, 3.8], [6.3, 4.2], [5.6, 5.6], [6.3, 4.2], [8.0, 3.6], [8.0, 2.0]]
