// `exomap bundle import euroc DIR --trajectory FILE`: EuRoC ASL folders (mav0/cam0, cam1).
// Each camera's sensor.yaml gives intrinsics, radial-tangential distortion and T_BS (the
// camera in the body frame); the body is the base. Depth comes from SGBM on the rectified
// pair, and the session's camera is the rectified left one.

#include "core/io/tum.h"
#include "import/euroc_rig.h"
#include "import/file_frames.h"
#include "import/importers.h"

namespace exomap::import {

namespace fs = std::filesystem;

core::StatusOr<core::Session> ImportEuroc(const fs::path& dir, const EurocOptions& euroc,
                                          const ImportOptions& options) {
  const fs::path mav = fs::exists(dir / "mav0") ? dir / "mav0" : dir;
  core::StatusOr<core::registration::StereoCalibration> read = ReadEurocRig(mav);
  if (!read.ok()) return read.status();
  const core::registration::StereoCalibration& rig = *read;
  core::registration::StereoDepthOptions sgbm;
  sgbm.max_depth = options.cloud.max_depth;
  auto rectifier = FrameRectifier::ForStereo(rig, sgbm);
  if (!rectifier.ok()) return rectifier.status();

  auto left = ListImageFolder(mav / "cam0" / "data", false);
  if (!left.ok()) return left.status();
  auto right = ListImageFolder(mav / "cam1" / "data", false);
  if (!right.ok()) return right.status();
  std::vector<double> right_times;
  for (const auto& [t, f] : *right) right_times.push_back(t);
  std::vector<FileFrame> frames;
  for (const auto& [t, f] : *left) {
    const int r = NearestIndex(right_times, t, 0.002);  // a stereo pair shares its trigger
    if (r >= 0) frames.push_back({t, f, (*right)[r].second});
  }
  auto trajectory = core::ReadTum(euroc.trajectory);
  if (!trajectory.ok()) return trajectory.status();
  ImportOptions o = options;
  if (o.name.empty()) o.name = dir.filename().string();
  const auto pose = [&](const FileFrame& f) {
    return PoseNear(*trajectory, f.t, euroc.max_time_difference);
  };
  return ImportFileFrames(frames, pose, *rectifier, 1.0, "euroc stereo",
                          "euroc|" + fs::absolute(dir).string() + "|" + euroc.trajectory + "|" +
                              std::to_string(o.first_frame) + ":" + std::to_string(o.last_frame),
                          o);
}

}  // namespace exomap::import
