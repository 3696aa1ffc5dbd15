#pragma once
// Options of the terrain stage (paper Sec. III-C): overhang filter, elevation grid and
// traversability. Defaults are the paper's (5 cm cells, s* = 0.4 m, h* = 0.15 m).

#include <string>
#include <vector>

namespace exomap::core::terrain {

struct TerrainOptions {
  double cell = 0.05;      // elevation cell size, metres
  double stride = 0.4;     // s*: nominal maximum stride; traversability neighbourhood radius
  double max_step = 0.15;  // h*: the highest step the exoskeleton can take
  // A cell more than this above the lowest ground within a stride is an obstacle (a wall,
  // a cabinet, a door frame, a step too high to take): its traversability is 0, and it
  // does not count against the ground beside it, which the planner's footprint check keeps
  // the body off anyway. Without this a 0.9 m door would be closed by the 0.4 m stride
  // window of both its frames, and a wall's foot (cells holding only its lowest points)
  // would make a 0.4 m band beside every wall untraversable. Just above max_step by
  // default (1 cm for depth noise); must exceed it; infinity gives the paper's plain rule.
  double obstacle_height = 0.16;
  // Overhang filter grids, coarse to fine; the last should equal `cell`. Each grid is
  // aligned to multiples of its resolution in the map frame (so a crop filters the same).
  std::vector<double> overhang_resolutions = {0.8, 0.4, 0.2, 0.1, 0.05};
  // Two points of one grid cell belong to the same height cluster when their z differ by
  // no more than this (after sorting by z). Must exceed the voxel spacing (5 cm) and stay
  // below the clearance under overhangs (tables ~0.7 m, door frames ~2 m).
  double height_gap = 0.25;
  // Vertices with the same label closer than this (x-y-z distance) are one place cluster.
  double cluster_link_distance = 2.0;
  // A vertex whose submap box is not given adds a cube of this half-side around it to
  // its cluster's crop volume (about the depth camera's useful range).
  double crop_margin = 3.0;

  // Empty when valid; otherwise says which option is wrong and why.
  std::string Validate() const;
};

}  // namespace exomap::core::terrain
