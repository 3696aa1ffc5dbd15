// `exomap bundle import tum-rgbd DIR --trajectory FILE`: TUM RGB-D benchmark folders.
// Colour and depth are associated by nearest timestamp, and each colour frame takes the
// trajectory pose nearest in time (as the benchmark's associate.py does). The trajectory
// is of the colour camera's optical frame; the base is put at the camera (optical_mount.h).

#include <opencv2/imgcodecs.hpp>

#include "core/io/tum.h"
#include "import/file_frames.h"
#include "import/importers.h"
#include "import/optical_mount.h"

namespace exomap::import {

core::StatusOr<core::Session> ImportTumRgbd(const std::filesystem::path& dir,
                                            const TumRgbdOptions& tum,
                                            const ImportOptions& options) {
  auto rgb = ListTumFile(dir / "rgb.txt");
  if (!rgb.ok()) return rgb.status();
  auto depth = ListTumFile(dir / "depth.txt");
  if (!depth.ok()) return depth.status();
  auto trajectory = core::ReadTum(tum.trajectory);
  if (!trajectory.ok()) return trajectory.status();
  std::vector<double> depth_times;
  for (const auto& [t, f] : *depth) depth_times.push_back(t);
  std::vector<FileFrame> frames;
  for (const auto& [t, color] : *rgb) {
    const int d = NearestIndex(depth_times, t, tum.max_time_difference);
    if (d >= 0) frames.push_back({t, color, (*depth)[d].second});
  }
  if (frames.empty()) {
    return core::NotFound(dir.string() + ": no colour image has a depth image within " +
                          std::to_string(tum.max_time_difference) + " s");
  }
  cv::Mat first = cv::imread(frames.front().color.string(), cv::IMREAD_UNCHANGED);
  if (first.empty()) return core::InvalidArgument(frames.front().color.string() + ": unreadable");
  const double K[9] = {tum.fx, 0, tum.cx, 0, tum.fy, tum.cy, 0, 0, 1};
  const Eigen::Isometry3d T_b_c = OpticalMount();
  auto rectifier = FrameRectifier::ForRgbd(first.cols, first.rows, K, {}, T_b_c);
  if (!rectifier.ok()) return rectifier.status();
  ImportOptions o = options;
  if (o.name.empty()) o.name = dir.filename().string();
  const auto pose = [&](const FileFrame& f) -> std::optional<Eigen::Isometry3d> {
    auto T_m_c = PoseNear(*trajectory, f.t, tum.max_time_difference);
    if (!T_m_c) return std::nullopt;
    return *T_m_c * T_b_c.inverse();
  };
  return ImportFileFrames(frames, pose, *rectifier, tum.depth_scale, "tum-rgbd",
                          "tum-rgbd|" + std::filesystem::absolute(dir).string() + "|" +
                              tum.trajectory + "|" + std::to_string(o.first_frame) + ":" +
                              std::to_string(o.last_frame),
                          o);
}

}  // namespace exomap::import
