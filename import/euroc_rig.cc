#include "import/euroc_rig.h"

#include <opencv2/core/persistence.hpp>
#include <string>
#include <vector>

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

core::StatusOr<core::registration::StereoCalibration> ReadEurocRig(const fs::path& folder) {
  core::registration::StereoCalibration rig;
  cv::Size left_size, right_size;
  EXOMAP_RETURN_IF_ERROR(ReadSensorYaml(folder / "cam0" / "sensor.yaml", &rig.K_left,
                                        &rig.dist_left, &rig.T_base_left, &left_size));
  EXOMAP_RETURN_IF_ERROR(ReadSensorYaml(folder / "cam1" / "sensor.yaml", &rig.K_right,
                                        &rig.dist_right, &rig.T_base_right, &right_size));
  if (left_size != right_size) return core::InvalidArgument("cam0 and cam1 differ in resolution");
  rig.width = left_size.width;
  rig.height = left_size.height;
  return rig;
}

}  // namespace exomap::import
