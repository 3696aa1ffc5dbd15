#pragma once
// The stereo rig of an EuRoC ASL folder: cam0/sensor.yaml and cam1/sensor.yaml, each with
// intrinsics [fu, fv, cu, cv], radial-tangential distortion, T_BS (the camera in the body
// frame) and the resolution.

#include <filesystem>

#include "core/common/status.h"
#include "core/registration/stereo_depth.h"

namespace exomap::import {

// Reads `folder`/cam0/sensor.yaml (left) and `folder`/cam1/sensor.yaml (right) into one
// rig, the body being the base. Errors name the file and what it lacks; two cameras of
// different resolution are InvalidArgument.
core::StatusOr<core::registration::StereoCalibration> ReadEurocRig(
    const std::filesystem::path& folder);

}  // namespace exomap::import
