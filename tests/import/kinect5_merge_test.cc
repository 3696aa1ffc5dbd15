// End to end on real Kinect frames: kinect5 imported through `exomap bundle import frames`
// as two sessions (frames 1-3 and 4-5, odometry = pose.txt with a documented perturbation,
// frame aligned to gravity) and uploaded to a real exomapd. The imported keyframes of the
// two sessions register to each other as pose.txt says, and the first session merges.
//
// The second session (two keyframes) is not asserted to merge: the merge keeps an
// inter-session edge only when at least 3 agree (core/merge EdgeConsistencyOptions::
// min_support) and yields at most one per keyframe; the test prints what the daemon said.
// Also here: the CLI's `bundle import rosbag2` on a generated bag (RunBinary lives here).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "client/bundle/bundle.h"
#include "core/io/tum.h"
#include "core/registration/features.h"
#include "core/registration/pnp_registration.h"
#include "core/registration/stereo_depth.h"
#include "tests/import/fixture_bags.h"
#include "tests/integration/daemon_process.h"
#include "tests/missing_data.h"

namespace exomap::import {
namespace {

namespace fs = std::filesystem;
using exomap::testing::CommandResult;
using exomap::testing::RunBinary;

// pose.txt (camera in world) as TUM lines at t = 1..5 s.
std::vector<Eigen::Isometry3d> ReadPoseTxt(const fs::path& file) {
  std::ifstream in(file);
  std::vector<Eigen::Isometry3d> poses;
  double x, y, z, qx, qy, qz, qw;
  while (in >> x >> y >> z >> qx >> qy >> qz >> qw) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(x, y, z);
    poses.push_back(T);
  }
  return poses;
}

// The odometry the sessions get: frame i (0-based) shifted i cm along x and turned
// i * 0.2 deg about z of the world, so the merge has drift to correct.
fs::path WriteOdometry(const std::vector<Eigen::Isometry3d>& truth, const fs::path& out) {
  std::vector<core::StampedPose> poses;
  for (size_t i = 0; i < truth.size(); ++i) {
    Eigen::Isometry3d T = truth[i];
    T.translation().x() += 0.01 * i;
    T.prerotate(Eigen::AngleAxisd(0.2 * i * M_PI / 180, Eigen::Vector3d::UnitZ()));
    poses.push_back({1.0 + i, core::Pose::FromIsometry(T)});
  }
  EXPECT_TRUE(core::WriteTumFile(out, poses).ok());
  return out;
}

// The camera: fx 518, fy 519, cx 325.5, cy 253.5, depth in mm; the base at the camera.
fs::path WriteCamera(const fs::path& out) {
  std::ofstream(out) << "camera:\n  width: 640\n  height: 480\n  fx: 518\n  fy: 519\n"
                        "  cx: 325.5\n  cy: 253.5\n  depth_scale: 1000\n  T_base_camera:\n"
                        "    translation: [0, 0, 0]\n    rotation_xyzw: [-0.5, 0.5, -0.5, 0.5]\n";
  return out;
}

TEST(Kinect5Merge, TwoImportedSessionsUploadAndRegisterAsPoseTxtSays) {
  const fs::path k5 = testing::RealData() / "rgbd_frames" / "kinect5";
  const std::string missing = exomap::testing::MissingData({k5 / "pose.txt"});
  if (!missing.empty()) GTEST_SKIP() << missing;
  exomap::testing::TempDir tmp;
  const auto truth = ReadPoseTxt(k5 / "pose.txt");
  ASSERT_EQ(truth.size(), 5u);
  const fs::path odometry = WriteOdometry(truth, tmp.path() / "odometry.txt");
  const fs::path camera = WriteCamera(tmp.path() / "camera.yaml");
  exomap::testing::DaemonProcess daemon;
  ASSERT_TRUE(daemon.Start(tmp.path() / "store" / "exomap.db")) << daemon.error();

  std::vector<std::string> states;
  std::vector<fs::path> bundles;
  const auto truth_camera = [&](int i) { return truth[i]; };
  for (const char* range : {"1:3", "4:5"}) {
    SCOPED_TRACE(range);
    const fs::path bundle = tmp.path() / (std::string("session_") + range[0]);
    CommandResult imported =
        RunBinary("exomap", {"bundle", "import", "frames", "--images", (k5 / "color").string(),
                             "--depth", (k5 / "depth").string(), "--trajectory", odometry.string(),
                             "--camera", camera.string(), "--frames", range, "--keyframe-interval",
                             "0", "--align-gravity", "--out", bundle.string()});
    ASSERT_EQ(imported.exit_code, 0) << imported.err;
    EXPECT_NE(imported.err.find("gravity: rotated the session frame"), std::string::npos)
        << imported.err;
    CommandResult up = RunBinary(
        "exomap", {"--server", daemon.address(), "upload", bundle.string(), "--wait", "--json"});
    ASSERT_EQ(up.exit_code, 0) << up.err;
    const nlohmann::json merge = nlohmann::json::parse(up.out);
    std::printf("kinect5 frames %s: %s, %d inter-session edges%s%s\n", range,
                merge["state"].get<std::string>().c_str(), merge["inter_session_edges"].get<int>(),
                merge["reason"].get<std::string>().empty() ? "" : ": ",
                merge["reason"].get<std::string>().c_str());
    states.push_back(merge["state"]);
    bundles.push_back(bundle);
  }
  EXPECT_EQ(states[0], "merged");

  // Every pair of keyframes across the sessions that registers (SIFT + PnP on the imported
  // colour and depth, as the merge does) agrees with pose.txt's relative pose; the odometry
  // perturbation is not in pose.txt, so this checks images, depth, camera and frames.
  auto a = client::ReadBundle(bundles[0]);
  auto b = client::ReadBundle(bundles[1]);
  ASSERT_TRUE(a.ok() && b.ok());
  namespace reg = core::registration;
  auto decode = [](const std::string& png, int flags) {
    return cv::imdecode(std::vector<uchar>(png.begin(), png.end()), flags);
  };
  const auto cam = reg::PinholeCamera::FromCalibration(a->header.camera);
  const Eigen::Isometry3d T_b_c = a->header.camera.T_base_camera.ToIsometry();
  int registered = 0;
  for (int q = 0; q < 2; ++q) {
    for (int c = 0; c < 3; ++c) {
      auto depth = reg::DepthFromUint16(decode(a->keyframes[c].depth_png, cv::IMREAD_UNCHANGED),
                                        a->header.camera.depth_scale);
      auto cf = reg::ExtractSift(decode(a->keyframes[c].color_png, cv::IMREAD_GRAYSCALE));
      auto qf = reg::ExtractSift(decode(b->keyframes[q].color_png, cv::IMREAD_GRAYSCALE));
      ASSERT_TRUE(depth.ok() && cf.ok() && qf.ok());
      const reg::RegistrationResult r = reg::Register(*qf, cam, *cf, *depth, cam);
      if (!r.ok()) continue;
      ++registered;
      const Eigen::Isometry3d truth =
          T_b_c * truth_camera(c).inverse() * truth_camera(3 + q) * T_b_c.inverse();
      const Eigen::Isometry3d e = truth.inverse() * r.T_base;
      const double dt = e.translation().norm();
      const double dr = Eigen::AngleAxisd(e.rotation()).angle() * 180 / M_PI;
      std::printf("kinect5 frame %d -> frame %d: %d inliers, %.1f mm / %.2f deg from pose.txt\n",
                  4 + q, 1 + c, r.inliers, dt * 1000, dr);
      EXPECT_LT(dt, 0.05);
      EXPECT_LT(dr, 2.0);
    }
  }
  EXPECT_GE(registered, 2);
}

// The CLI on a generated bag: it says which topics it picked, writes a bundle that
// `exomap bundle validate` accepts, and fails with exit status 1 naming a missing topic.
TEST(BundleImportCli, Rosbag2PicksTopicsWritesAValidBundleAndNamesMissingTopics) {
  std::string why;
  const fs::path bags = testing::FixtureBags(&why);
  if (bags.empty()) GTEST_SKIP() << "no generated ROS 2 bags: " << why;
  exomap::testing::TempDir tmp;
  const fs::path out = tmp.path() / "bundle";
  CommandResult imported =
      RunBinary("exomap", {"bundle", "import", "rosbag2", (bags / "loop_pairs_db3").string(),
                           "--out", out.string(), "--keyframe-interval", "0", "--name", "loops"});
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  for (const char* line : {"colour:      /cam0/image_raw\n", "right:       /cam1/image_raw",
                           "odometry:    /odom\n", "imu:         /imu0\n"}) {
    EXPECT_NE(imported.err.find(line), std::string::npos) << line << " in\n" << imported.err;
  }
  EXPECT_NE(imported.out.find("4 keyframes, 3 odometry edges"), std::string::npos) << imported.out;
  CommandResult valid = RunBinary("exomap", {"bundle", "validate", out.string()});
  EXPECT_EQ(valid.exit_code, 0) << valid.err;
  CommandResult missing =
      RunBinary("exomap", {"bundle", "import", "rosbag2", (bags / "loop_pairs_mcap_zstd").string(),
                           "--out", (tmp.path() / "none").string(), "--odom-topic", "/wheel_odom"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("missing topic /wheel_odom (--odom-topic)"), std::string::npos)
      << missing.err;
}

}  // namespace
}  // namespace exomap::import
