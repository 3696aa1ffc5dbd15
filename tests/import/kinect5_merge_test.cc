// End to end on real Kinect frames: kinect5 imported through `exomap bundle import frames`
// as two sessions (frames 1-3 and 4-5, odometry = pose.txt with a documented perturbation,
// the second in an odometry frame of its own, each aligned to gravity) and uploaded to a real exomapd. Both sessions merge (the second,
// two keyframes, under the merge's short-session rule: both its keyframes register and
// agree within the stricter gate, core/merge EdgeConsistencyOptions); after one rigid
// alignment the merged poses lie within 5 cm / 2 deg of pose.txt, the imported keyframes
// register to each other as pose.txt says, and a path is planned on the merged terrain.
// Also here: the CLI's `bundle import rosbag2` on a generated bag (RunBinary lives here).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "client/bundle/bundle.h"
#include "client/exomap_client.h"
#include "client/navigation_client.h"
#include "core/io/tum.h"
#include "core/planning/planner_options.h"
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

// The odometry a session gets: frame i (0-based) shifted i cm along x and turned i * 0.2 deg
// about z of the world, so the merge has drift to correct, all in the session's own odometry
// frame, `T_own_world` (pose.txt's world for the first session).
fs::path WriteOdometry(const std::vector<Eigen::Isometry3d>& truth,
                       const Eigen::Isometry3d& T_own_world, const fs::path& out) {
  std::vector<core::StampedPose> poses;
  for (size_t i = 0; i < truth.size(); ++i) {
    Eigen::Isometry3d T = truth[i];
    T.translation().x() += 0.01 * i;
    T.prerotate(Eigen::AngleAxisd(0.2 * i * M_PI / 180, Eigen::Vector3d::UnitZ()));
    poses.push_back({1.0 + i, core::Pose::FromIsometry(T_own_world * T)});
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

// The merged base poses of `sessions` by frame index (0-based; the odometry stamps frame i at
// t = 1 + i), read from the daemon; fails the test when a session is not in the map frame.
std::map<int, Eigen::Isometry3d> MergedPoses(const std::string& address,
                                             const std::vector<std::string>& sessions) {
  client::ExomapClient client(address);
  std::map<int, Eigen::Isometry3d> poses;
  for (const std::string& id : sessions) {
    auto trajectory = client.GetTrajectory(id);
    EXPECT_TRUE(trajectory.ok()) << trajectory.status().ToString();
    if (!trajectory.ok()) continue;
    EXPECT_FALSE(trajectory->disconnected) << id;
    for (const client::TrajectoryPose& p : trajectory->poses) {
      poses[static_cast<int>(std::lround(p.timestamp)) - 1] = p.T_map_base.ToIsometry();
    }
  }
  return poses;
}

// The rigid transform (no scale, Eigen::umeyama) that best maps the poses `from` onto `to`:
// their positions and the tips of their 1 m axes, since five positions along a nearly
// straight 2 m path leave the rotation about the path undetermined.
Eigen::Isometry3d RigidFit(const std::vector<Eigen::Isometry3d>& from,
                           const std::vector<Eigen::Isometry3d>& to) {
  Eigen::Matrix3Xd a(3, 4 * from.size()), b(3, 4 * to.size());
  for (size_t i = 0; i < from.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d tip =
          k == 0 ? Eigen::Vector3d(Eigen::Vector3d::Zero()) : Eigen::Vector3d(Eigen::Vector3d::Unit(k - 1));
      a.col(4 * i + k) = from[i] * tip;
      b.col(4 * i + k) = to[i] * tip;
    }
  }
  Eigen::Isometry3d T;
  T.matrix() = Eigen::umeyama(a, b, /*with_scaling=*/false);
  return T;
}

// The centre of the terrain cell nearest `p` (x-y) on which the planner's body fits at any
// heading: every cell within `radius` observed and traversable; nullopt when there is none.
std::optional<Eigen::Vector2d> NearestFloorForTheBody(const core::terrain::ElevationMap& map,
                                                      const Eigen::Vector2d& p, double radius) {
  const core::terrain::GridGeometry& g = map.grid;
  const int r = static_cast<int>(std::ceil(radius / g.resolution));
  auto walkable = [&](int col, int row) {
    if (!g.Contains(col, row)) return false;
    const int64_t i = g.Index(col, row);
    return map.IsKnown(i) && map.traversability[i] > 0;
  };
  auto fits = [&](int col, int row) {
    for (int dr = -r; dr <= r; ++dr) {
      for (int dc = -r; dc <= r; ++dc) {
        if (std::hypot(dc, dr) * g.resolution <= radius && !walkable(col + dc, row + dr)) {
          return false;
        }
      }
    }
    return true;
  };
  std::optional<Eigen::Vector2d> best;
  for (int row = 0; row < g.height; ++row) {
    for (int col = 0; col < g.width; ++col) {
      const Eigen::Vector2d c = g.CenterOf(col, row);
      if ((!best || (c - p).norm() < (*best - p).norm()) && fits(col, row)) best = c;
    }
  }
  return best;
}

TEST(Kinect5Merge, TwoImportedSessionsMergeAsPoseTxtSaysAndAPathIsPlannedOnTheirTerrain) {
  const fs::path k5 = testing::RealData() / "rgbd_frames" / "kinect5";
  const std::string missing = exomap::testing::MissingData({k5 / "pose.txt"});
  if (!missing.empty()) GTEST_SKIP() << missing;
  exomap::testing::TempDir tmp;
  const auto truth = ReadPoseTxt(k5 / "pose.txt");
  ASSERT_EQ(truth.size(), 5u);
  // The second recording's odometry starts in a frame of its own, as a separate recording
  // does: pose.txt's world moved 3 m and turned 30 deg about its vertical (-y, the Kinect's
  // down); only the merge can put it back.
  Eigen::Isometry3d T_second_world = Eigen::Isometry3d::Identity();
  T_second_world.rotate(Eigen::AngleAxisd(30 * M_PI / 180, Eigen::Vector3d::UnitY()));
  T_second_world.translation() = Eigen::Vector3d(3, 0, 1);
  const fs::path odometry[] = {
      WriteOdometry(truth, Eigen::Isometry3d::Identity(), tmp.path() / "odometry_1.txt"),
      WriteOdometry(truth, T_second_world, tmp.path() / "odometry_2.txt")};
  const fs::path camera = WriteCamera(tmp.path() / "camera.yaml");
  exomap::testing::DaemonProcess daemon;
  ASSERT_TRUE(daemon.Start(tmp.path() / "store" / "exomap.db")) << daemon.error();

  std::vector<std::string> states, ids;
  std::vector<int> edges;
  std::vector<fs::path> bundles;
  const auto truth_camera = [&](int i) { return truth[i]; };
  for (const char* range : {"1:3", "4:5"}) {
    SCOPED_TRACE(range);
    const fs::path& trajectory = odometry[bundles.size()];
    const fs::path bundle = tmp.path() / (std::string("session_") + range[0]);
    CommandResult imported =
        RunBinary("exomap", {"bundle", "import", "frames", "--images", (k5 / "color").string(),
                             "--depth", (k5 / "depth").string(), "--trajectory", trajectory.string(),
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
    ids.push_back(merge["session_id"]);
    edges.push_back(merge["inter_session_edges"]);
    bundles.push_back(bundle);
  }
  EXPECT_EQ(states[0], "merged");
  EXPECT_EQ(states[1], "merged") << "the two-keyframe session links to the first";
  EXPECT_GE(edges[1], 1);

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

  // The merged poses of all five frames, after one rigid alignment, against pose.txt (the
  // base's truth: camera pose times the camera's mount): the second session moved from its
  // own frame (3 m, 30 deg away) onto the first, the odometry's perturbation (up to 4 cm and
  // 0.8 deg at frame 5) not left in it.
  const std::map<int, Eigen::Isometry3d> merged = MergedPoses(daemon.address(), ids);
  ASSERT_EQ(merged.size(), 5u);
  std::vector<Eigen::Isometry3d> estimate, base_truth;
  for (const auto& [i, T] : merged) {
    estimate.push_back(T);
    base_truth.push_back(truth[i] * T_b_c.inverse());
  }
  const Eigen::Isometry3d align = RigidFit(estimate, base_truth);
  const double moved =
      (b->header.vertices.front().T_m_b.translation - merged.at(3).translation()).norm();
  std::printf("kinect5 frame 4: the merge moved it %.2f m from its uploaded pose\n", moved);
  EXPECT_GT(moved, 2.0) << "the second session was not moved out of its own frame";
  for (size_t i = 0; i < estimate.size(); ++i) {
    const Eigen::Isometry3d e = base_truth[i].inverse() * align * estimate[i];
    const double dt = e.translation().norm();
    const double dr = Eigen::AngleAxisd(e.rotation()).angle() * 180 / M_PI;
    std::printf("kinect5 frame %zu merged: %.1f mm / %.2f deg from pose.txt\n", i + 1, dt * 1000,
                dr);
    EXPECT_LT(dt, 0.05) << "frame " << i + 1;
    EXPECT_LT(dr, 2.0) << "frame " << i + 1;
  }

  // A path on the merged (gravity-aligned) terrain from the floor under camera 4 (where the
  // second session starts; the planner counts the floor along a session's own walk as
  // walkable, as no camera sees the floor under it) to the floor the first session saw
  // ahead: the cell nearest 2 m ahead of camera 1 where the body (0.5 x 0.5 m, radius
  // 0.354 m) fits on observed walkable terrain. Were the second session misplaced, camera 4
  // would stand off the floor or in another part of the map.
  //
  // Not planned: a path from camera 1 itself. Cameras 1 and 2 stand outside the terrain's
  // grid (it covers observed cells only: the Kinect, 1.45 m up and looking 17 deg down,
  // first sees floor about 1.8 m ahead), and the floor between camera 3 and camera 4 is
  // neither observed nor walked by either session (their walks are separate polylines), so
  // the first session's walk is DISCONNECTED from the second's (core/pipeline
  // layer_parts.cc WalkedLines, core/planning MarkWalkedCells).
  client::NavigationClient navigation(daemon.address());
  auto terrain = navigation.GetElevationMap();
  ASSERT_TRUE(terrain.ok()) << terrain.status().ToString();
  const Eigen::Vector2d camera4 = merged.at(3).translation().head<2>();
  const Eigen::Vector3d ahead1 = merged.at(0) * Eigen::Vector3d(2, 0, 0);  // base x: forward
  const double body_radius = core::planning::PlannerOptions{}.CircumRadius();  // the server's
  const auto goal = NearestFloorForTheBody(terrain->map, ahead1.head<2>(), body_radius);
  ASSERT_TRUE(goal) << "no observed floor in the merged terrain where the body fits";
  std::printf("kinect5 terrain: %d x %d cells; goal %.2f m from 2 m ahead of camera 1\n",
              terrain->map.grid.width, terrain->map.grid.height, (*goal - ahead1.head<2>()).norm());
  EXPECT_LT((*goal - ahead1.head<2>()).norm(), 1.5) << "the first camera's floor is missing";
  auto plan = navigation.Plan(camera4, *goal);
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  std::printf("kinect5 plan: %s, %.2f m, %zu waypoints%s%s\n", client::PlanStatusProtoName(plan->status),
              plan->length, plan->waypoints.size(), plan->message.empty() ? "" : ": ",
              plan->message.c_str());
  ASSERT_TRUE(plan->ok()) << plan->message;
  EXPECT_GE(plan->length, (*goal - camera4).norm() - 0.1);
  EXPECT_EQ(plan->version, 2) << "planned on the map with both sessions";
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
  // Refused by the gravity check once every keyframe has been written: no bundle is left,
  // half or whole.
  const fs::path refused = tmp.path() / "refused";
  CommandResult tilted =
      RunBinary("exomap", {"bundle", "import", "rosbag2", (bags / "loop_pairs_db3").string(),
                           "--out", refused.string(), "--keyframe-interval", "0", "--max-tilt",
                           "0"});
  EXPECT_EQ(tilted.exit_code, 1);
  EXPECT_NE(tilted.err.find("against gravity"), std::string::npos) << tilted.err;
  EXPECT_FALSE(fs::exists(refused));
  EXPECT_FALSE(fs::exists(refused.string() + ".partial"));
}

}  // namespace
}  // namespace exomap::import
