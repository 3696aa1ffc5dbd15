// End to end through ROS 2 bags written by tools nobody here wrote (the Foxglove npm
// libraries, tests/import/fixtures/make_bags.mjs) from the real EuRoC V1_01 images and
// ground truth: every storage format and compression imports to the same valid bundle,
// and the imported loop-pair keyframes register to the ground-truth relative pose.

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "client/bundle/bundle.h"
#include "core/registration/features.h"
#include "core/registration/pnp_registration.h"
#include "core/registration/stereo_depth.h"
#include "import/importers.h"
#include "tests/import/fixture_bags.h"

namespace exomap::import {
namespace {

namespace fs = std::filesystem;

#define REQUIRE_FIXTURE_BAGS(dir)                  \
  std::string why;                                 \
  const fs::path dir = testing::FixtureBags(&why); \
  if (dir.empty()) GTEST_SKIP() << "no generated ROS 2 bags: " << why

Rosbag2Options TfPoses() {
  Rosbag2Options t;
  t.odom_frame = "world";
  t.base_frame = "body";
  return t;
}

ImportOptions EveryFrame() {
  ImportOptions o;
  o.keyframes.interval = 0;  // every frame is a keyframe
  return o;
}

fs::path Temp(const std::string& name) { return testing::ScratchDir(name); }

const char* kFormats[] = {"mcap_none", "mcap_zstd", "mcap_lz4", "db3"};

TEST(Rosbag2Import, EveryStorageAndCompressionGivesTheSameValidBundle) {
  REQUIRE_FIXTURE_BAGS(bags);
  std::optional<core::Session> first;
  for (const char* format : kFormats) {
    SCOPED_TRACE(format);
    auto session =
        ImportRosbag2(bags / (std::string("loop_pairs_") + format), TfPoses(), EveryFrame());
    ASSERT_TRUE(session.ok()) << session.status().ToString();
    const fs::path out = Temp(std::string("bundle_") + format);
    ASSERT_TRUE(client::WriteBundle(*session, out).ok());
    auto read = client::ReadBundle(out);
    ASSERT_TRUE(read.ok()) << read.status().ToString();
    ASSERT_EQ(read->keyframes.size(), 4u);
    EXPECT_GT(read->header.camera.stereo_baseline, 0.1);  // EuRoC: 11 cm
    for (const core::Keyframe& k : read->keyframes) {
      EXPECT_FALSE(k.right_png.empty());
      EXPECT_GT(k.cloud.size(), 500u) << "vertex " << k.vertex_id;
    }
    // Vertex times are the image stamps, in time order: img_1, img_0, img_3, img_2.
    const double expected[] = {1403715288.312143104, 1403715386.762142976, 1403715400.262142976,
                               1403715400.762142976};
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(read->header.vertices[i].timestamp, expected[i], 1e-6);
    }
    if (!first) {
      first = std::move(*session);
      continue;
    }
    // Only the id (derived from the bag's path) and the name (its folder) may differ.
    core::SessionHeader a = session->header, b = first->header;
    a.id = b.id = a.name = b.name = "";
    EXPECT_EQ(a, b);
    EXPECT_NE(session->header.id, first->header.id);
    for (size_t i = 0; i < first->keyframes.size(); ++i) {
      EXPECT_TRUE(session->keyframes[i] == first->keyframes[i]) << "keyframe " << i;
    }
  }
}

// The relative base pose of two keyframes by SIFT + PnP against the candidate's depth.
core::registration::RegistrationResult RegisterKeyframes(const core::Session& s, int candidate,
                                                         int query) {
  namespace reg = core::registration;
  auto decode = [](const std::string& png, int flags) {
    return cv::imdecode(std::vector<uchar>(png.begin(), png.end()), flags);
  };
  const core::Keyframe& c = s.keyframes[candidate];
  const core::Keyframe& q = s.keyframes[query];
  auto depth =
      reg::DepthFromUint16(decode(c.depth_png, cv::IMREAD_UNCHANGED), s.header.camera.depth_scale);
  auto cand = reg::ExtractSift(decode(c.color_png, cv::IMREAD_GRAYSCALE));
  auto qf = reg::ExtractSift(decode(q.color_png, cv::IMREAD_GRAYSCALE));
  reg::RegistrationResult r;
  if (!depth.ok() || !cand.ok() || !qf.ok()) {
    r.status = core::Internal("decoding or features failed");
    return r;
  }
  const auto cam = reg::PinholeCamera::FromCalibration(s.header.camera);
  return reg::Register(*qf, cam, *cand, *depth, cam);
}

TEST(Rosbag2Import, LoopPairKeyframesRegisterToTheGroundTruth) {
  REQUIRE_FIXTURE_BAGS(bags);
  auto session = ImportRosbag2(bags / "loop_pairs_mcap_zstd", TfPoses(), EveryFrame());
  ASSERT_TRUE(session.ok()) << session.status().ToString();
  // Vertices in time order: 0 = img_1 (query), 1 = img_0 (candidate), 2 = img_3 (query),
  // 3 = img_2 (candidate). The vertex poses are the ground truth (from /tf).
  for (auto [candidate, query] : {std::pair{1, 0}, std::pair{3, 2}}) {
    SCOPED_TRACE("candidate vertex " + std::to_string(candidate));
    const auto r = RegisterKeyframes(*session, candidate, query);
    ASSERT_TRUE(r.ok()) << r.status.ToString();
    const auto& v = session->header.vertices;
    const Eigen::Isometry3d truth =
        v[candidate].T_m_b.ToIsometry().inverse() * v[query].T_m_b.ToIsometry();
    const Eigen::Isometry3d error = truth.inverse() * r.T_base;
    const double dt = error.translation().norm();
    const double dr = Eigen::AngleAxisd(error.rotation()).angle() * 180 / M_PI;
    std::printf("imported loop pair %d <- %d: %d inliers, error %.1f mm / %.3f deg\n", candidate,
                query, r.inliers, dt * 1000, dr);
    EXPECT_LT(dt, 0.03);
    EXPECT_LT(dr, 1.0);
  }
}

TEST(Rosbag2Import, OdometryTopicWeightsEdgesByItsCovariance) {
  REQUIRE_FIXTURE_BAGS(bags);
  std::vector<std::string> log;
  ImportOptions o = EveryFrame();
  o.log = [&](const std::string& line) { log.push_back(line); };
  auto session = ImportRosbag2(bags / "loop_pairs_db3", Rosbag2Options{}, o);
  ASSERT_TRUE(session.ok()) << session.status().ToString();
  bool picked_odom = false, weighted = false;
  for (const std::string& line : log) {
    picked_odom = picked_odom || line == "odometry:    /odom";
    weighted = weighted || line.find("3 of 3 edges weighted from the source's covariance") == 0 ||
               line.find("odometry: 3 of 3 edges weighted") == 0;
  }
  EXPECT_TRUE(picked_odom);
  EXPECT_TRUE(weighted);
  // The fixture's covariance is isotropic and grows 1e-6 per message: each step's
  // information is isotropic too (the default would weigh rotation and translation apart).
  for (const core::Edge& e : session->header.edges) {
    EXPECT_NEAR(e.information(0, 0), e.information(5, 5), 1e-6 * e.information(0, 0));
    EXPECT_NEAR(e.information(0, 1), 0, 1e-9 * e.information(0, 0));
    EXPECT_GT(e.information(0, 0), 1e3);
  }
}

TEST(Rosbag2Import, FramesRangeAndKeyframeSpacing) {
  REQUIRE_FIXTURE_BAGS(bags);
  ImportOptions o = EveryFrame();
  o.first_frame = 3;
  o.last_frame = 7;
  auto range = ImportRosbag2(bags / "v1_start_mcap_lz4", TfPoses(), o);
  ASSERT_TRUE(range.ok()) << range.status().ToString();
  ASSERT_EQ(range->keyframes.size(), 5u);
  EXPECT_NEAR(range->header.vertices[0].timestamp, 1403715273.462142976, 1e-6);  // 3rd image
  // Defaults for a walking person: a keyframe per 0.3 m / 15 deg / 5 s. The first 12 images
  // (0.55 s) of V1_01 move less than that, so only the first is kept.
  auto spaced = ImportRosbag2(bags / "v1_start_mcap_lz4", TfPoses(), ImportOptions{});
  ASSERT_TRUE(spaced.ok()) << spaced.status().ToString();
  const auto& v = spaced->header.vertices;
  for (size_t i = 1; i < v.size(); ++i) {
    const Eigen::Isometry3d step = v[i - 1].T_m_b.ToIsometry().inverse() * v[i].T_m_b.ToIsometry();
    EXPECT_TRUE(step.translation().norm() >= 0.3 ||
                Eigen::AngleAxisd(step.rotation()).angle() >= 15 * M_PI / 180 ||
                v[i].timestamp - v[i - 1].timestamp >= 5);
  }
  EXPECT_LT(v.size(), range->keyframes.size() + 7);
}

TEST(Rosbag2Import, MissingTopicsAreNamed) {
  REQUIRE_FIXTURE_BAGS(bags);
  Rosbag2Options t = TfPoses();
  t.depth_topic = "/camera/depth";
  auto missing = ImportRosbag2(bags / "loop_pairs_mcap_none", t, EveryFrame());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("missing topic /camera/depth (--depth-topic)"),
            std::string::npos)
      << missing.status().ToString();
  Rosbag2Options wrong_type = TfPoses();
  wrong_type.color_topic = "/cam0/camera_info";
  auto typed = ImportRosbag2(bags / "loop_pairs_db3", wrong_type, EveryFrame());
  ASSERT_FALSE(typed.ok());
  EXPECT_NE(typed.status().message().find("is sensor_msgs/msg/CameraInfo, not"), std::string::npos)
      << typed.status().ToString();
  Rosbag2Options bad_frame = TfPoses();
  bad_frame.base_frame = "base_link";
  auto frames = ImportRosbag2(bags / "loop_pairs_db3", bad_frame, EveryFrame());
  ASSERT_FALSE(frames.ok());
  EXPECT_NE(frames.status().message().find("base_link"), std::string::npos)
      << frames.status().ToString();
}

TEST(Rosbag2Import, ImuGivesTheGravityCheckWhateverTheBaseFrame) {
  REQUIRE_FIXTURE_BAGS(bags);
  // The base may be the body (where the IMU is) or the camera: the IMU's mount from
  // /tf_static brings its specific force into the map frame either way.
  for (const char* base : {"body", "cam0"}) {
    SCOPED_TRACE(base);
    std::vector<std::string> log;
    ImportOptions o = EveryFrame();
    o.log = [&](const std::string& line) { log.push_back(line); };
    Rosbag2Options t = TfPoses();
    t.base_frame = base;
    auto session = ImportRosbag2(bags / "loop_pairs_mcap_lz4", t, o);
    ASSERT_TRUE(session.ok()) << session.status().ToString();
    bool picked = false, checked = false;
    for (const std::string& line : log) {
      picked = picked || line == "imu:         /imu0";
      checked = checked || (line.find("gravity: the session frame is tilted 0.0 deg (from the "
                                      "IMU (") == 0);
    }
    EXPECT_TRUE(picked);
    EXPECT_TRUE(checked) << (log.empty() ? "" : log.back());
  }
}

}  // namespace
}  // namespace exomap::import
