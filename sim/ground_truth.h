#pragma once
// Ground truth beside a simulated bundle: ground_truth/poses.txt (TUM, world frame, the
// base frame's true pose at each vertex's timestamp), world.ply (the world's surfaces during
// the walk, sampled on a grid of `spacing` inside the walked area's bounding box plus a
// margin) and changes.ply (points of object surfaces added, label 1, and removed, label 2,
// relative to the world before this walk's changes; float32 x y z + int32 label).

#include <Eigen/Geometry>
#include <filesystem>

#include "core/common/status.h"
#include "sim/session_sim.h"
#include "sim/world.h"

namespace exomap::sim {

// How densely and how far around the walk the world is sampled.
struct GroundTruthOptions {
  double spacing = 0.01;  // metres between samples on each surface
  double margin = 2.0;    // metres around the walked area's (x, y) bounding box
};

// The region of the world ground truth covers: the trajectory's x, y box plus margin,
// from just below the lowest floor or ramp to just above the highest ceiling, wall, object
// or ramp.
Eigen::AlignedBox3f GroundTruthBounds(const World& world, const Trajectory& trajectory,
                                      double margin);

// Writes dir/ground_truth/{poses.txt, world.ply, changes.ply}; errors name the file.
core::Status WriteGroundTruth(const std::filesystem::path& dir, const SessionSimResult& result,
                              const World& before, const World& during,
                              const GroundTruthOptions& options);

}  // namespace exomap::sim
