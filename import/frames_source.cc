// `exomap bundle import frames --images DIR [--depth DIR] --trajectory FILE --camera YAML`:
// any SLAM's keyframes. The camera comes from a bundle's session.yaml (its `camera:` map is
// enough); poses are of the camera unless --trajectory-of-base.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>

#include "core/io/tum.h"
#include "import/file_frames.h"
#include "import/importers.h"

namespace exomap::import {
namespace {

namespace fs = std::filesystem;

// Reads session.yaml's camera map; errors name the file and the key.
core::StatusOr<core::CameraCalibration> ReadCamera(const std::string& file) {
  try {
    const YAML::Node cam = YAML::LoadFile(file)["camera"];
    if (!cam) return core::InvalidArgument(file + ": no 'camera' map");
    core::CameraCalibration c;
    c.width = cam["width"].as<int>();
    c.height = cam["height"].as<int>();
    c.fx = cam["fx"].as<double>();
    c.fy = cam["fy"].as<double>();
    c.cx = cam["cx"].as<double>();
    c.cy = cam["cy"].as<double>();
    c.depth_scale = cam["depth_scale"] ? cam["depth_scale"].as<double>() : 1000.0;
    if (const YAML::Node T = cam["T_base_camera"]) {
      const auto t = T["translation"].as<std::vector<double>>();
      const auto q = T["rotation_xyzw"].as<std::vector<double>>();
      if (t.size() != 3 || q.size() != 4) {
        return core::InvalidArgument(file + ": T_base_camera needs 3 + 4 numbers");
      }
      c.T_base_camera.translation = Eigen::Vector3d(t[0], t[1], t[2]);
      c.T_base_camera.rotation = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized();
    }
    return c;
  } catch (const YAML::Exception& e) {
    return core::InvalidArgument(file + ": " + e.what());
  }
}

}  // namespace

core::StatusOr<core::Session> ImportFrames(const FramesOptions& f, const ImportOptions& options) {
  auto camera = ReadCamera(f.camera_yaml);
  if (!camera.ok()) return camera.status();
  if (f.depth.empty()) {
    return core::InvalidArgument(
        "--depth is required: a bundle keyframe needs a depth image "
        "(for stereo recordings use the euroc or rosbag2 importer)");
  }
  auto trajectory = core::ReadTum(f.trajectory);
  if (!trajectory.ok()) return trajectory.status();
  auto images = ListImageFolder(f.images, true);
  if (!images.ok()) return images.status();
  auto depths = ListImageFolder(f.depth, true);
  if (!depths.ok()) return depths.status();
  if (depths->size() != images->size()) {
    return core::InvalidArgument(f.images + " and " + f.depth + " hold " +
                                 std::to_string(images->size()) + " and " +
                                 std::to_string(depths->size()) + " images");
  }
  // Timed names take the trajectory pose nearest in time; untimed ones the pose of the same
  // rank, which needs as many poses as images.
  const bool timed = std::all_of(images->begin(), images->end(), [&](const auto& e) {
    return e.second.stem().string().find_first_not_of("0123456789.") == std::string::npos;
  });
  if (!timed && trajectory->size() != images->size()) {
    return core::InvalidArgument(f.trajectory + " has " + std::to_string(trajectory->size()) +
                                 " poses for " + std::to_string(images->size()) +
                                 " images whose names are not timestamps");
  }
  std::vector<FileFrame> frames;
  for (size_t i = 0; i < images->size(); ++i) {
    const double t = timed ? (*images)[i].first : (*trajectory)[i].t;
    frames.push_back({t, (*images)[i].second, (*depths)[i].second});
  }
  const Eigen::Isometry3d T_b_c = camera->T_base_camera.ToIsometry();
  const auto pose = [&](const FileFrame& frame) -> std::optional<Eigen::Isometry3d> {
    auto T = PoseNear(*trajectory, frame.t, f.max_time_difference);
    if (!T) return std::nullopt;
    return f.trajectory_of_base ? *T : *T * T_b_c.inverse();
  };
  auto rectifier = FrameRectifier::ForRgbd(
      camera->width, camera->height,
      std::array<double, 9>{camera->fx, 0, camera->cx, 0, camera->fy, camera->cy, 0, 0, 1}.data(),
      {}, T_b_c);
  if (!rectifier.ok()) return rectifier.status();
  ImportOptions o = options;
  if (o.name.empty()) o.name = fs::path(f.images).parent_path().filename().string();
  return ImportFileFrames(frames, pose, *rectifier, camera->depth_scale, "frames",
                          "frames|" + fs::absolute(f.images).string() + "|" + f.trajectory + "|" +
                              std::to_string(o.first_frame) + ":" + std::to_string(o.last_frame),
                          o);
}

}  // namespace exomap::import
