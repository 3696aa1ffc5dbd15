// The folder importers on the real data beside the checkout: EuRoC V1_01 (stereo, depth
// from SGBM), the Kinect frames through `frames` as two sessions, TUM RGB-D frames; and
// their errors on bad input.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "client/bundle/bundle.h"
#include "core/io/tum.h"
#include "import/importers.h"
#include "import/optical_mount.h"
#include "tests/import/fixture_bags.h"
#include "tests/missing_data.h"

namespace exomap::import {
namespace {

namespace fs = std::filesystem;
using testing::RealData;

fs::path Temp(const std::string& name) { return testing::ScratchDir(name); }

ImportOptions EveryFrame() {
  ImportOptions o;
  o.keyframes.interval = 0;
  return o;
}

core::Status WriteAndValidate(const core::Session& s, const std::string& name) {
  const fs::path out = Temp(name) / "bundle";
  EXOMAP_RETURN_IF_ERROR(client::WriteBundle(s, out));
  auto read = client::ReadBundle(out);
  return read.ok() ? core::Status::Ok() : read.status();
}

TEST(EurocImport, StereoFolderImportsWithDepthAndMatchesTheBag) {
  const fs::path dir = RealData() / "euroc_images" / "V1_01_start";
  const fs::path gt = RealData() / "euroc_groundtruth" / "V1_01_easy.txt";
  const std::string missing = exomap::testing::MissingData({dir / "cam1" / "sensor.yaml", gt});
  if (!missing.empty()) GTEST_SKIP() << missing;
  EurocOptions e;
  e.trajectory = gt.string();
  ImportOptions o = EveryFrame();
  o.last_frame = 6;
  auto session = ImportEuroc(dir, e, o);
  ASSERT_TRUE(session.ok()) << session.status().ToString();
  ASSERT_EQ(session->keyframes.size(), 6u);
  EXPECT_TRUE(WriteAndValidate(*session, "euroc").ok());
  EXPECT_NEAR(session->header.vertices[0].timestamp, 1403715273.262142976, 1e-6);
  EXPECT_NEAR(session->header.camera.stereo_baseline, 0.110, 0.002);
  for (const core::Keyframe& k : session->keyframes) EXPECT_GT(k.cloud.size(), 500u);

  // The same images through a generated ROS 2 bag give the same keyframes.
  std::string why;
  const fs::path bags = testing::FixtureBags(&why);
  if (bags.empty()) GTEST_SKIP() << "no generated bags to compare with: " << why;
  Rosbag2Options tf;
  tf.odom_frame = "world";
  tf.base_frame = "body";
  auto from_bag = ImportRosbag2(bags / "v1_start_db3", tf, o);
  ASSERT_TRUE(from_bag.ok()) << from_bag.status().ToString();
  ASSERT_EQ(from_bag->keyframes.size(), 6u);
  // The bag carries T_BS as a quaternion: the same camera up to rounding.
  const core::CameraCalibration &a = from_bag->header.camera, &b = session->header.camera;
  EXPECT_NEAR(a.fx, b.fx, 1e-6);
  EXPECT_NEAR(a.cx, b.cx, 1e-6);
  EXPECT_NEAR(a.stereo_baseline, b.stereo_baseline, 1e-9);
  EXPECT_TRUE(a.T_base_camera.ToIsometry().isApprox(b.T_base_camera.ToIsometry(), 1e-9));
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(from_bag->keyframes[i].color_png, session->keyframes[i].color_png) << i;
    EXPECT_EQ(from_bag->keyframes[i].depth_png, session->keyframes[i].depth_png) << i;
    EXPECT_LT((from_bag->header.vertices[i].T_m_b.translation -
               session->header.vertices[i].T_m_b.translation)
                  .norm(),
              1e-4);
  }
}

// kinect5's pose.txt as a TUM trajectory at t = 1..5 s, with a documented perturbation so
// that it is odometry, not ground truth: frame i (1-based) is shifted (i-1) cm along x and
// turned (i-1) * 0.2 deg about z.
fs::path Kinect5Trajectory(const fs::path& out) {
  std::ifstream in(RealData() / "rgbd_frames" / "kinect5" / "pose.txt");
  std::vector<core::StampedPose> poses;
  double x, y, z, qx, qy, qz, qw;
  for (int i = 0; in >> x >> y >> z >> qx >> qy >> qz >> qw; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(x + 0.01 * i, y, z);
    T.prerotate(Eigen::AngleAxisd(0.2 * i * M_PI / 180, Eigen::Vector3d::UnitZ()));
    poses.push_back({1.0 + i, core::Pose::FromIsometry(T)});
  }
  EXPECT_TRUE(core::WriteTumFile(out, poses).ok());
  return out;
}

fs::path Kinect5Camera(const fs::path& out) {
  std::ofstream yaml(out);
  yaml << "camera:\n  width: 640\n  height: 480\n  fx: 518\n  fy: 519\n  cx: 325.5\n"
          "  cy: 253.5\n  depth_scale: 1000\n  T_base_camera:\n    translation: [0, 0, 0]\n"
          "    rotation_xyzw: [-0.5, 0.5, -0.5, 0.5]\n";
  return out;
}

TEST(FramesImport, Kinect5AsTwoSessions) {
  const fs::path k5 = RealData() / "rgbd_frames" / "kinect5";
  const std::string missing = exomap::testing::MissingData({k5 / "pose.txt"});
  if (!missing.empty()) GTEST_SKIP() << missing;
  const fs::path tmp = Temp("kinect5");
  FramesOptions f;
  f.images = (k5 / "color").string();
  f.depth = (k5 / "depth").string();
  f.trajectory = Kinect5Trajectory(tmp / "odometry.txt").string();
  f.camera_yaml = Kinect5Camera(tmp / "camera.yaml").string();
  for (auto [first, last] : {std::pair{1, 3}, std::pair{4, 5}}) {
    ImportOptions o = EveryFrame();
    o.first_frame = first;
    o.last_frame = last;
    o.gravity.align = true;  // the Kinect world frame is not level (see below)
    o.labels_csv = (tmp / "labels.csv").string();
    std::ofstream(o.labels_csv) << "start,end,label\n1,2.5,hall\n3,5,dining\n";
    auto s = ImportFrames(f, o);
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    ASSERT_EQ(int(s->keyframes.size()), last - first + 1);
    EXPECT_TRUE(WriteAndValidate(*s, "k5_" + std::to_string(first)).ok());
    EXPECT_DOUBLE_EQ(s->header.vertices[0].timestamp, first);
    EXPECT_EQ(s->header.vertices[0].label, first == 1 ? "hall" : "dining");
    EXPECT_EQ(s->header.vertices.back().label, "dining");
    // The base pose is the camera pose with the mount taken off, then rotated to gravity:
    // relative poses are the trajectory's.
    auto trajectory = core::ReadTum(f.trajectory);
    ASSERT_TRUE(trajectory.ok());
    const Eigen::Isometry3d T_b_c = s->header.camera.T_base_camera.ToIsometry();
    const auto& v = s->header.vertices;
    const Eigen::Isometry3d step_m =
        (v[0].T_m_b.ToIsometry() * T_b_c).inverse() * (v[1].T_m_b.ToIsometry() * T_b_c);
    const Eigen::Isometry3d step_t = (*trajectory)[first - 1].pose.ToIsometry().inverse() *
                                     (*trajectory)[first].pose.ToIsometry();
    EXPECT_TRUE(step_m.isApprox(step_t, 1e-6));
    // Aligned to gravity, the cameras look roughly level: their image y axis points down.
    const Eigen::Vector3d camera_down =
        v[0].T_m_b.rotation * (T_b_c.rotation() * Eigen::Vector3d::UnitY());
    EXPECT_LT(camera_down.z(), -0.7) << camera_down.transpose();
    EXPECT_GT(s->keyframes[0].cloud.size(), 1000u);
  }
  // Without --align-gravity the Kinect world frame (its floor is ~107 deg from +z) is
  // refused, naming the tilt.
  auto refused = ImportFrames(f, EveryFrame());
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), core::StatusCode::kFailedPrecondition);
  EXPECT_NE(refused.status().message().find("deg against gravity (from the floor plane"),
            std::string::npos)
      << refused.status().ToString();
}

TEST(TumRgbdImport, AssociatesColourDepthAndTrajectory) {
  const fs::path pair = RealData() / "rgbd_frames" / "pnp_pair";
  const std::string missing = exomap::testing::MissingData({pair / "1_depth.png"});
  if (!missing.empty()) GTEST_SKIP() << missing;
  const fs::path dir = Temp("tum");
  std::ofstream(dir / "rgb.txt") << "# color images\n10.000 " << (pair / "1.png").string()
                                 << "\n11.000 " << (pair / "2.png").string() << "\n";
  std::ofstream(dir / "depth.txt") << "10.005 " << (pair / "1_depth.png").string() << "\n11.004 "
                                   << (pair / "2_depth.png").string() << "\n";
  std::ofstream(dir / "traj.txt") << "9.999 0 0 0 0 0 0 1\n10.998 0.1 0 0 0 0 0 1\n";
  TumRgbdOptions t;
  t.trajectory = (dir / "traj.txt").string();
  t.fx = 520.9, t.fy = 521.0, t.cx = 325.1, t.cy = 249.7;
  ImportOptions o = EveryFrame();
  o.gravity.max_tilt_deg = 180;  // the made-up trajectory keeps the optical frame: y down
  auto s = ImportTumRgbd(dir, t, o);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_EQ(s->keyframes.size(), 2u);
  EXPECT_TRUE(WriteAndValidate(*s, "tum").ok());
  // The camera moved 10 cm along its own x (right): the base (x forward, y left) moves -y.
  const Eigen::Vector3d step =
      s->header.vertices[1].T_m_b.translation - s->header.vertices[0].T_m_b.translation;
  EXPECT_NEAR(step.norm(), 0.1, 1e-9);

  std::ofstream(dir / "rgb.txt") << "11.0 a.png\n10.0 b.png\n";
  auto disorder = ImportTumRgbd(dir, t, o);
  ASSERT_FALSE(disorder.ok());
  EXPECT_NE(disorder.status().message().find("rgb.txt: timestamps out of order at entry 2"),
            std::string::npos)
      << disorder.status().ToString();
}

TEST(FileSourcesBadInput, MissingFilesAreNamed) {
  const fs::path dir = Temp("bad");
  EurocOptions e;
  e.trajectory = (dir / "none.txt").string();
  auto euroc = ImportEuroc(dir, e, ImportOptions{});
  ASSERT_FALSE(euroc.ok());
  EXPECT_NE(euroc.status().message().find("cam0/sensor.yaml"), std::string::npos)
      << euroc.status().ToString();
  FramesOptions f;
  f.camera_yaml = (dir / "session.yaml").string();
  std::ofstream(f.camera_yaml) << "name: x\n";
  auto frames = ImportFrames(f, ImportOptions{});
  ASSERT_FALSE(frames.ok());
  EXPECT_NE(frames.status().message().find("no 'camera' map"), std::string::npos);
  TumRgbdOptions t;
  auto tum = ImportTumRgbd(dir, t, ImportOptions{});
  ASSERT_FALSE(tum.ok());
  EXPECT_NE(tum.status().message().find("rgb.txt"), std::string::npos);
}

}  // namespace
}  // namespace exomap::import
