#pragma once
// How the planner sees the exoskeleton and how big its roadmap grows (paper Sec. III-D:
// body box 0.5 x 0.5 x 1.8 m over the traversable cells of the merged elevation map).

#include <string>

namespace exomap::core::planning {

struct PlannerOptions {
  // The body: a footprint_x (along the heading) by footprint_y rectangle centred on the
  // pose, and a column body_height high above the ground.
  double footprint_x = 0.5, footprint_y = 0.5, body_height = 1.8;
  double min_traversability = 0.0;  // a cell is walkable when its traversability exceeds it
  // Occupied voxels lower than this above a cell's ground belong to the ground or a step;
  // voxels between floor_clearance and body_height block the cell (overhangs).
  double floor_clearance = 0.15;

  // Roadmap construction (OMPL PRM): stops at max_milestones or roadmap_seconds.
  int max_milestones = 12000;
  double roadmap_seconds = 20.0;
  unsigned seed = 1;
  int roadmap_neighbors = 10;  // k of PRM's k-nearest connection strategy
  // Share of samples drawn near obstacles (clearance below the footprint's half-diagonal):
  // doors and corridors get milestones although they are a small part of the floor.
  double narrow_sample_share = 0.5;

  // Queries: start and goal are joined to up to query_neighbors milestones within
  // query_radius metres by valid straight motions.
  int query_neighbors = 8;
  double query_radius = 3.0;
  bool shortcut = true;  // shorten the graph path with straight valid motions

  // Returns true when the options are usable; otherwise says why in *why (if not null).
  bool IsValid(std::string* why) const;
  // Half the footprint's diagonal: no obstacle nearer than this can touch it at any yaw.
  double CircumRadius() const;
  // Half the footprint's shorter side: an obstacle nearer than this touches it at any yaw.
  double InRadius() const;
};

}  // namespace exomap::core::planning
