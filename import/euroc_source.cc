// `exomap bundle import euroc DIR --trajectory FILE`: EuRoC ASL folders (mav0/cam0, cam1).
// Each camera's sensor.yaml gives intrinsics, radial-tangential distortion and T_BS (the
// camera in the body frame); the body is the base. Depth comes from SGBM on the rectified
// pair, and the session's camera is the rectified left one.

#include <opencv2/core/persistence.hpp>

#include "core/io/tum.h"
#include "import/file_frames.h"
#include "import/importers.h"

namespace exomap::import {
namespace {

namespace fs = std::filesystem;

// Reads one sensor.yaml into the rig's side; errors name the file.
core::Status ReadSensorYaml(const fs::path& file, cv::Matx33d* K, cv::Mat* dist,
                            Eigen::Isometry3d* T_BS, cv::Size* size) {
  try {
    cv::FileStorage fsr(file.string(), cv::FileStorage::READ);
    if (!fsr.isOpened()) return core::NotFound(file.string() + ": cannot open");
    std::vector<double> in, d, t;
    std::vector<int> res;
    fsr["intrinsics"] >> in;
    fsr["distortion_coefficients"] >> d;
    fsr["T_BS"]["data"] >> t;
    fsr["resolution"] >> res;
    std::string model;
    fsr["distortion_model"] >> model;
    if (in.size() != 4 || (d.size() != 4 && d.size() != 5) || t.size() != 16 || res.size() != 2) {
      return core::InvalidArgument(file.string() + ": needs intrinsics [fu, fv, cu, cv], 4 or 5 " +
                                   "distortion_coefficients, T_BS data (16) and resolution");
    }
    if (!model.empty() && model != "radial-tangential" && model != "radtan") {
      return core::InvalidArgument(file.string() + ": distortion_model '" + model +
                                   "' is not supported (radial-tangential only)");
    }
    *K = cv::Matx33d(in[0], 0, in[2], 0, in[1], in[3], 0, 0, 1);
    *dist = cv::Mat(d, true).reshape(1, 1);
    Eigen::Matrix4d m;
    for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = t[i];
    T_BS->matrix() = m;
    *size = cv::Size(res[0], res[1]);
    return core::Status::Ok();
  } catch (const cv::Exception& e) {
    return core::InvalidArgument(file.string() + ": " + e.what());
  }
}

}  // namespace

core::StatusOr<core::Session> ImportEuroc(const fs::path& dir, const EurocOptions& euroc,
                                          const ImportOptions& options) {
  const fs::path mav = fs::exists(dir / "mav0") ? dir / "mav0" : dir;
  core::registration::StereoCalibration rig;
  cv::Size left_size, right_size;
  EXOMAP_RETURN_IF_ERROR(ReadSensorYaml(mav / "cam0" / "sensor.yaml", &rig.K_left, &rig.dist_left,
                                        &rig.T_base_left, &left_size));
  EXOMAP_RETURN_IF_ERROR(ReadSensorYaml(mav / "cam1" / "sensor.yaml", &rig.K_right, &rig.dist_right,
                                        &rig.T_base_right, &right_size));
  if (left_size != right_size) return core::InvalidArgument("cam0 and cam1 differ in resolution");
  rig.width = left_size.width;
  rig.height = left_size.height;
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
