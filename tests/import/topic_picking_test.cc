// Picking a bag's topics by type and name, and refusing flags that name the wrong thing.

#include "import/topic_picking.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "import/ros_messages.h"
#include "tests/import/mcap_writer.h"
#include "tests/temp_dir.h"

namespace exomap::import {
namespace {

namespace fs = std::filesystem;

// An MCAP file with one (empty-payload) message on each of `topics` (name, type).
fs::path BagWith(const std::vector<std::pair<std::string, std::string>>& topics,
                 const std::string& name) {
  testing::McapWriter w;
  w.Header();
  uint16_t id = 1;
  for (const auto& [topic, type] : topics) {
    w.Schema(id, type);
    w.Channel(id, id, topic);
    w.Message(id, 1000 + id, std::string("\x00\x01\x00\x00", 4));
    ++id;
  }
  w.DataEnd();
  w.Footer();
  static const fs::path dir = exomap::testing::ScratchDir("topic_picking");
  const fs::path file = dir / (name + ".mcap");
  std::ofstream(file, std::ios::binary) << w.bytes();
  return file;
}

const std::vector<std::pair<std::string, std::string>> kRig = {
    {"/camera/infra1/image_rect_raw", kImageType},
    {"/camera/color/image_raw", kImageType},
    {"/camera/aligned_depth_to_color/image_raw", kImageType},
    {"/camera/color/camera_info", kCameraInfoType},
    {"/camera/infra1/camera_info", kCameraInfoType},
    {"/cam1/image_raw", kImageType},
    {"/cam1/camera_info", kCameraInfoType},
    {"/odometry/filtered", kOdometryType},
    {"/imu/data", kImuType},
};

TEST(TopicPicking, ByTypeAndNameAndSaysWhatItPicked) {
  auto bag = OpenBag(BagWith(kRig, "rig"));
  ASSERT_TRUE(bag.ok()) << bag.status().ToString();
  Rosbag2Options t;
  std::vector<std::string> log;
  ASSERT_TRUE(PickTopics(**bag, &t, [&](const std::string& l) { log.push_back(l); }).ok());
  EXPECT_EQ(t.color_topic, "/camera/color/image_raw");  // "color" before any later hint
  EXPECT_EQ(t.depth_topic, "/camera/aligned_depth_to_color/image_raw");
  EXPECT_EQ(t.right_topic, "");  // depth wins over a right image picked by name
  EXPECT_EQ(t.camera_info_topic, "/camera/color/camera_info");
  EXPECT_EQ(t.odom_topic, "/odometry/filtered");
  EXPECT_EQ(t.imu_topic, "/imu/data");
  EXPECT_EQ(log.front(), "colour:      /camera/color/image_raw");

  Rosbag2Options stereo;
  stereo.right_topic = "/cam1/image_raw";
  ASSERT_TRUE(PickTopics(**bag, &stereo, nullptr).ok());
  EXPECT_EQ(stereo.right_topic, "/cam1/image_raw");  // given: kept, and no depth
  EXPECT_EQ(stereo.depth_topic, "");
  EXPECT_EQ(stereo.right_camera_info_topic, "/cam1/camera_info");
}

TEST(TopicPicking, RefusesWrongFlagsAndMissingTopics) {
  auto bag = OpenBag(BagWith(kRig, "flags"));
  ASSERT_TRUE(bag.ok());
  Rosbag2Options both;
  both.depth_topic = "/camera/aligned_depth_to_color/image_raw";
  both.right_topic = "/cam1/image_raw";
  EXPECT_NE(PickTopics(**bag, &both, nullptr).message().find("not both"), std::string::npos);
  Rosbag2Options typed;
  typed.odom_topic = "/imu/data";
  EXPECT_NE(PickTopics(**bag, &typed, nullptr).message().find("is sensor_msgs/msg/Imu, not"),
            std::string::npos);
  Rosbag2Options half_tf;
  half_tf.odom_frame = "odom";
  EXPECT_NE(PickTopics(**bag, &half_tf, nullptr).message().find("go together"), std::string::npos);

  auto no_odom = OpenBag(
      BagWith({{"/rgb", kImageType}, {"/depth", kImageType}, {"/rgb/camera_info", kCameraInfoType}},
              "no_odom"));
  ASSERT_TRUE(no_odom.ok());
  Rosbag2Options t;
  const core::Status s = PickTopics(**no_odom, &t, nullptr);
  EXPECT_NE(s.message().find("missing topic: no nav_msgs/msg/Odometry topic"), std::string::npos)
      << s.ToString();
  auto no_depth = OpenBag(BagWith({{"/rgb", kImageType}}, "no_depth"));
  ASSERT_TRUE(no_depth.ok());
  Rosbag2Options fresh;
  EXPECT_NE(PickTopics(**no_depth, &fresh, nullptr).message().find("no depth image and no right"),
            std::string::npos);
}

}  // namespace
}  // namespace exomap::import
