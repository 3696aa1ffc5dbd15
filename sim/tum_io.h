#pragma once
// TUM trajectories ("t tx ty tz qx qy qz qw" per line, seconds and metres): reading,
// writing and pose interpolation at given times (linear translation, slerp rotation).

#include <filesystem>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/session/session.h"

namespace exomap::sim {

// One timestamped pose of a trajectory.
struct StampedPose {
  double t = 0;  // seconds
  core::Pose pose;
};

// A trajectory ordered by strictly increasing time.
using Trajectory = std::vector<StampedPose>;

// Parses TUM text: skips blank lines, '#' comments and one non-numeric header line;
// accepts "%.Ne" numbers (EuRoC estimates). Quaternions are normalised. Errors name
// `source_name` and the line; times must strictly increase.
core::StatusOr<Trajectory> ParseTum(std::istream& in, const std::string& source_name);

// Reads a TUM file; errors name the file.
core::StatusOr<Trajectory> ReadTum(const std::filesystem::path& path);

// Writes TUM text with a "# timestamp tx ty tz qx qy qz qw" header and full precision.
void WriteTum(std::ostream& out, const Trajectory& trajectory);

// Writes a TUM file, creating parent directories; errors name the file.
core::Status WriteTumFile(const std::filesystem::path& path, const Trajectory& trajectory);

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
