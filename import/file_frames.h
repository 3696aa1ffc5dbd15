#pragma once
// The part shared by the importers of image folders (TUM RGB-D, EuRoC, any SLAM's
// keyframes): frames with a time, a pose and image files, chosen as keyframes and loaded
// one at a time.

#include <filesystem>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/io/tum.h"
#include "core/session/session.h"
#include "import/frame_rectifier.h"
#include "import/import_options.h"

namespace exomap::import {

struct FileFrame {
  double t = 0;  // seconds
  std::filesystem::path color;
  std::filesystem::path second;  // 16-bit depth (RGB-D) or the right image (stereo)
};

// Timestamped names of a folder: "<t> <file>" lines of TUM's rgb.txt / depth.txt, or the
// files of a folder whose stems are times (seconds, or nanoseconds when > 1e12), or (when
// `allow_untimed`) the files in sorted order with t = their 1-based position.
core::StatusOr<std::vector<std::pair<double, std::filesystem::path>>> ListTumFile(
    const std::filesystem::path& list);
core::StatusOr<std::vector<std::pair<double, std::filesystem::path>>> ListImageFolder(
    const std::filesystem::path& dir, bool allow_untimed);

// The index of the entry nearest t within max_dt, or -1 (entries sorted by time).
int NearestIndex(const std::vector<double>& times, double t, double max_dt);

// The pose of the trajectory nearest t within max_dt (TUM association), or nullopt.
std::optional<Eigen::Isometry3d> PoseNear(const std::vector<core::StampedPose>& trajectory,
                                          double t, double max_dt);

// Chooses keyframes among `frames` (in time order; --frames applied here), loads each
// keyframe's images (colour 8-bit, depth PNG/PGM in units of 1/depth_scale m, or the right
// image for a stereo rectifier), and builds the session. `T_m_b` gives each frame's base
// pose or nullopt (frame skipped).
core::StatusOr<core::Session> ImportFileFrames(
    const std::vector<FileFrame>& frames,
    const std::function<std::optional<Eigen::Isometry3d>(const FileFrame&)>& T_m_b,
    const FrameRectifier& rectifier, double depth_scale, const std::string& device,
    const std::string& id_text, const ImportOptions& options);

}  // namespace exomap::import
