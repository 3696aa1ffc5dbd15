// The pieces every importer shares: keyframe selection, the cloud, odometry information,
// labels, TF lookups and the gravity check (refuse naming the tilt, or rotate to gravity).

#include "import/session_builder.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>

#include "import/gravity.h"
#include "import/keyframe_selection.h"
#include "import/labels.h"
#include "import/optical_mount.h"
#include "import/tf_buffer.h"
#include "tests/temp_dir.h"

namespace exomap::import {
namespace {

Eigen::Isometry3d Pose(double x, double y, double yaw_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0);
  T.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

TEST(KeyframeSelector, TakesTheFirstFrameThenDistanceRotationOrTime) {
  KeyframeOptions o;  // 0.3 m, 15 deg, 5 s
  KeyframeSelector s(o);
  EXPECT_TRUE(s.Offer(0.0, Pose(0, 0, 0)));
  EXPECT_FALSE(s.Offer(0.1, Pose(0.2, 0, 0)));
  EXPECT_TRUE(s.Offer(0.2, Pose(0.31, 0, 0)));  // 0.31 m from the last keyframe
  EXPECT_FALSE(s.Offer(0.3, Pose(0.31, 0, 10)));
  EXPECT_TRUE(s.Offer(0.4, Pose(0.31, 0, 16)));  // 16 deg
  EXPECT_FALSE(s.Offer(5.3, Pose(0.31, 0, 16)));
  EXPECT_TRUE(s.Offer(5.4, Pose(0.31, 0, 16)));  // 5 s standing still
}

// A camera 1.2 m above the base origin, pitched down 35 degrees, looking at the floor z = 0.
core::CameraCalibration FloorCamera() {
  core::CameraCalibration cam;
  cam.width = 160;
  cam.height = 120;
  cam.fx = cam.fy = 120;
  cam.cx = 79.5;
  cam.cy = 59.5;
  Eigen::Isometry3d T = OpticalMount();
  T.prerotate(Eigen::AngleAxisd(35 * M_PI / 180, Eigen::Vector3d::UnitY()));
  T.translation() = Eigen::Vector3d(0.1, 0, 1.2);
  cam.T_base_camera = core::Pose::FromIsometry(T);
  return cam;
}

cv::Mat FloorDepth(const core::CameraCalibration& cam) {
  const Eigen::Isometry3d T_b_c = cam.T_base_camera.ToIsometry();
  cv::Mat depth(cam.height, cam.width, CV_32F, cv::Scalar(0));
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray =
          T_b_c.rotation() * Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1);
      if (ray.z() < -1e-3) depth.at<float>(v, u) = float(-T_b_c.translation().z() / ray.z());
    }
  }
  return depth;
}

TEST(CloudFromDepth, BackProjectsIntoTheBaseFrameAndDownsamples) {
  const core::CameraCalibration cam = FloorCamera();
  CloudOptions o;
  const auto cloud = CloudFromDepth(FloorDepth(cam), cam, o);
  ASSERT_GT(cloud.size(), 200u);
  EXPECT_LT(cloud.size(), size_t(cam.width * cam.height / 4));
  for (const Eigen::Vector3f& p : cloud) {
    EXPECT_NEAR(p.z(), 0, 1e-3);  // the floor, in the base frame
    EXPECT_GT(p.x(), 0);          // in front of the base
  }
  o.voxel_size = 0.5;
  EXPECT_LT(CloudFromDepth(FloorDepth(cam), cam, o).size(), cloud.size() / 4);
}

// Three keyframes walking 0.5 m forward in a map frame tilted by `tilt_deg` about x; `sink`
// becomes ImportOptions::keyframe_sink.
core::StatusOr<core::Session> Walk(
    double tilt_deg, bool align, std::vector<std::string>* log,
    std::function<core::Status(const core::Keyframe&)> sink = {}) {
  ImportOptions o;
  o.gravity.align = align;
  o.log = [log](const std::string& line) { log->push_back(line); };
  o.keyframe_sink = std::move(sink);
  const core::CameraCalibration cam = FloorCamera();
  SessionBuilder builder(o, cam, "test", "walk");
  const Eigen::Isometry3d tilt(Eigen::AngleAxisd(tilt_deg * M_PI / 180, Eigen::Vector3d::UnitX()));
  for (int i = 0; i < 3; ++i) {
    KeyframeInput in;
    in.timestamp = 100 + i;
    in.T_m_b = tilt * Pose(0.5 * i, 0, 5 * i);
    in.color = cv::Mat(cam.height, cam.width, CV_8UC1, cv::Scalar(100 + i));
    in.depth = FloorDepth(cam);
    EXOMAP_RETURN_IF_ERROR(builder.Add(in));
  }
  return builder.Finish();
}

TEST(GravityCheck, RefusesATiltedFrameNamingTheTilt) {
  std::vector<std::string> log;
  auto tilted = Walk(8.0, false, &log);
  ASSERT_FALSE(tilted.ok());
  EXPECT_EQ(tilted.status().code(), core::StatusCode::kFailedPrecondition);
  EXPECT_NE(tilted.status().message().find("tilted 8.0 deg against gravity (from the floor plane"),
            std::string::npos)
      << tilted.status().ToString();
  EXPECT_NE(tilted.status().message().find("--align-gravity"), std::string::npos);
}

TEST(GravityCheck, AlignsATiltedFrameToGravity) {
  std::vector<std::string> log;
  auto aligned = Walk(8.0, true, &log);
  ASSERT_TRUE(aligned.ok()) << aligned.status().ToString();
  for (const core::Vertex& v : aligned->header.vertices) {
    const Eigen::Vector3d up = v.T_m_b.rotation * Eigen::Vector3d::UnitZ();
    EXPECT_LT(std::acos(std::min(1.0, up.z())) * 180 / M_PI, 0.2) << "vertex " << v.id;
  }
  // The edges are relative and do not change; the walk is level after the rotation.
  EXPECT_NEAR(aligned->header.vertices[2].T_m_b.translation.z(),
              aligned->header.vertices[0].T_m_b.translation.z(), 1e-3);
  auto level = Walk(0.0, false, &log);
  ASSERT_TRUE(level.ok()) << level.status().ToString();
  EXPECT_NE(log.back().find("tilted 0.0 deg"), std::string::npos) << log.back();
}

TEST(SessionBuilder, HandsEachKeyframeToTheSinkInsteadOfKeepingIt) {
  std::vector<std::string> log;
  auto kept = Walk(0.0, false, &log);
  ASSERT_TRUE(kept.ok()) << kept.status().ToString();
  std::vector<core::Keyframe> sunk;
  auto streamed = Walk(0.0, false, &log, [&](const core::Keyframe& k) {
    sunk.push_back(k);
    return core::Status::Ok();
  });
  ASSERT_TRUE(streamed.ok()) << streamed.status().ToString();
  EXPECT_TRUE(streamed->keyframes.empty());
  EXPECT_EQ(streamed->header.vertices.size(), 3u);
  EXPECT_EQ(streamed->header.edges.size(), 2u);
  ASSERT_EQ(sunk.size(), kept->keyframes.size());
  for (size_t i = 0; i < sunk.size(); ++i) {
    EXPECT_EQ(sunk[i].vertex_id, kept->keyframes[i].vertex_id);
    EXPECT_EQ(sunk[i].color_png, kept->keyframes[i].color_png);
    EXPECT_EQ(sunk[i].depth_png, kept->keyframes[i].depth_png);
    EXPECT_EQ(sunk[i].cloud, kept->keyframes[i].cloud);
  }
  // The sink's error (a full disk) stops the import with its message.
  auto full = Walk(0.0, false, &log, [](const core::Keyframe& k) {
    return k.vertex_id < 1 ? core::Status::Ok() : core::InvalidArgument("out.partial: disk full");
  });
  EXPECT_EQ(full.status().message(), "out.partial: disk full");
}

TEST(GravityCheck, ImuAndCeilingCases) {
  auto imu = UpFromImu({{0.1, 0, 9.8}, {-0.1, 0, 9.8}, {0, 0.5, 9.8}});
  ASSERT_TRUE(imu.has_value());
  EXPECT_NEAR(imu->TiltDeg(), std::atan2(0.5 / 3, 9.8) * 180 / M_PI, 1e-6);
  EXPECT_FALSE(UpFromImu({}).has_value());
  // A ceiling above the bases is not a floor.
  std::vector<Eigen::Vector3d> ceiling;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) ceiling.emplace_back(0.1 * i, 0.1 * j, 2.5);
  }
  EXPECT_FALSE(UpFromFloor(ceiling, {{1, 1, 0.5}}).has_value());
  EXPECT_TRUE(UpFromFloor(ceiling, {{1, 1, 3.5}}).has_value());
}

TEST(StepInformation, FromCovarianceGrowthElseTheDefault) {
  const Eigen::Isometry3d a = Pose(0, 0, 90), b = Pose(0, 1, 90);
  core::Matrix6d c0 = core::Matrix6d::Identity() * 1e-4, c1 = c0;
  c1(0, 0) += 4e-4;  // x grows in the map frame: the step's y in a's (rotated) frame
  c1(1, 1) += 1e-4;
  c1(2, 2) += 1e-4;
  for (int i = 3; i < 6; ++i) c1(i, i) += 1e-6;
  bool used = false;
  const core::Matrix6d info = StepInformation(a, b, c0, c1, OdometryNoise{}, &used);
  EXPECT_TRUE(used);
  EXPECT_NEAR(info(1, 1), 1 / 4e-4, 1e-3);
  EXPECT_NEAR(info(0, 0), 1 / 1e-4, 1e-3);
  // A covariance that shrinks is no step covariance: the default (1 m step: 5 cm, 0.5 deg).
  const core::Matrix6d fallback = StepInformation(a, b, c1, c0, OdometryNoise{}, &used);
  EXPECT_FALSE(used);
  EXPECT_NEAR(fallback(0, 0), 1 / (0.05 * 0.05), 1e-6);
  const double sr = 0.5 * M_PI / 180;
  EXPECT_NEAR(fallback(3, 3), 1 / (sr * sr), 1e-3);
  StepInformation(a, b, std::nullopt, c1, OdometryNoise{}, &used);
  EXPECT_FALSE(used);
}

TEST(Labels, RangesAndErrorsWithLines) {
  const std::string path = (exomap::testing::ScratchDir("labels") / "labels.csv").string();
  std::ofstream(path) << "start,end,label\n# hall first\n10,20,hall\n20.5,30,office\n";
  auto ranges = ReadLabelRanges(path);
  ASSERT_TRUE(ranges.ok()) << ranges.status().ToString();
  EXPECT_EQ(LabelAt(*ranges, 15), "hall");
  EXPECT_EQ(LabelAt(*ranges, 20.2), "");
  EXPECT_EQ(LabelAt(*ranges, 30), "office");
  std::ofstream(path) << "10,20,hall\n30,25,office\n";
  auto backwards = ReadLabelRanges(path);
  ASSERT_FALSE(backwards.ok());
  EXPECT_NE(backwards.status().message().find(":2: start is after end"), std::string::npos);
  std::ofstream(path) << "10,20,Big Hall\n";
  EXPECT_FALSE(ReadLabelRanges(path).ok());
}

TEST(TfBuffer, ChainsStaticAndInterpolatedLinks) {
  auto tf_at = [](const std::string& parent, const std::string& child, int64_t ns, double x) {
    RosTransformStamped t;
    t.header.frame_id = parent;
    t.header.sec = int32_t(ns / 1000000000);
    t.header.nanosec = uint32_t(ns % 1000000000);
    t.child_frame_id = child;
    t.transform.translation = Eigen::Vector3d(x, 0, 0);
    return RosTfMessage{{t}};
  };
  TfBuffer tf;
  tf.Add(tf_at("odom", "base", 1000000000, 0.0), false);
  tf.Add(tf_at("odom", "base", 2000000000, 1.0), false);
  tf.Add(tf_at("base", "camera", 0, 0.25), true);
  auto T = tf.Lookup("odom", "camera", 1500000000);
  ASSERT_TRUE(T.ok()) << T.status().ToString();
  EXPECT_NEAR(T->translation().x(), 0.75, 1e-12);
  auto inverse = tf.Lookup("camera", "odom", 1500000000);
  ASSERT_TRUE(inverse.ok());
  EXPECT_NEAR(inverse->translation().x(), -0.75, 1e-12);
  EXPECT_FALSE(tf.Lookup("odom", "base", 3000000000).ok());  // 1 s past the last sample
  tf.Add(tf_at("map", "other", 0, 0), true);
  auto apart = tf.Lookup("odom", "other", 1500000000);
  ASSERT_FALSE(apart.ok());
  EXPECT_NE(apart.status().message().find("not connected"), std::string::npos);
  EXPECT_NE(tf.Lookup("odom", "imu", 0).status().message().find("no frame 'imu'"),
            std::string::npos);
}

}  // namespace
}  // namespace exomap::import
