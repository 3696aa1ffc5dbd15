#pragma once
// Trajectories of the simulator: timestamped poses as core's TUM reader and writer
// (core/io/tum.h) read and write them, and pose interpolation at given times (linear
// translation, slerp rotation).

#include <vector>

#include "core/common/status.h"
#include "core/io/tum.h"

namespace exomap::sim {

using core::StampedPose;

// A trajectory ordered by strictly increasing time.
using Trajectory = std::vector<StampedPose>;

// The pose at time t, interpolated between its neighbours (slerp for rotation).
// Fails when t lies outside [front().t, back().t] by more than `tolerance` seconds
// (within the tolerance, the end pose is returned).
core::StatusOr<core::Pose> InterpolatePose(const Trajectory& trajectory, double t,
                                           double tolerance = 1e-6);

// Interpolates at every time in `times`; fails on the first time out of range.
core::StatusOr<Trajectory> InterpolateAt(const Trajectory& trajectory,
                                         const std::vector<double>& times,
                                         double tolerance = 1e-6);

// Sum of translation distances between consecutive poses, metres.
double PathLength(const Trajectory& trajectory);

}  // namespace exomap::sim
