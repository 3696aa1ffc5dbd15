#include "import/topic_picking.h"

#include <algorithm>

#include "import/ros_messages.h"

namespace exomap::import {
namespace {

bool Contains(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }

std::vector<std::string> TopicsOfType(const BagReader& bag, const std::string& type) {
  std::vector<std::string> names;
  for (const BagTopic& t : bag.topics()) {
    if (t.type == type && t.message_count != 0) names.push_back(t.name);
  }
  return names;
}

core::Status CheckNamed(const BagReader& bag, const std::string& name, const char* type,
                        const char* flag) {
  const BagTopic* t = bag.FindTopic(name);
  std::string list;
  for (const std::string& n : TopicsOfType(bag, type)) list += (list.empty() ? "" : ", ") + n;
  if (!t) {
    return core::NotFound(bag.description() + ": missing topic " + name + " (" + flag +
                          "); topics of type " + type + ": " + (list.empty() ? "none" : list));
  }
  if (t->type != type) {
    return core::InvalidArgument(bag.description() + ": topic " + name + " (" + flag + ") is " +
                                 t->type + ", not " + type);
  }
  return core::Status::Ok();
}

// The topic among `candidates` that shares the most leading characters with `like`.
std::string Closest(const std::vector<std::string>& candidates, const std::string& like) {
  std::string best;
  size_t best_common = 0;
  for (const std::string& c : candidates) {
    size_t n = 0;
    while (n < c.size() && n < like.size() && c[n] == like[n]) ++n;
    if (best.empty() || n > best_common) best = c, best_common = n;
  }
  return best;
}

void PickImages(const BagReader& bag, Rosbag2Options* t) {
  std::vector<std::string> colour;
  for (const std::string& name : TopicsOfType(bag, kImageType)) {
    if (name == t->color_topic || name == t->depth_topic || name == t->right_topic) continue;
    const bool depth = Contains(name, "depth");
    const bool right = Contains(name, "right") || Contains(name, "cam1");
    if (depth && t->depth_topic.empty()) {
      t->depth_topic = name;
    } else if (right && !depth && t->right_topic.empty()) {
      t->right_topic = name;
    } else if (!depth && !right) {
      colour.push_back(name);
    }
  }
  if (t->color_topic.empty() && !colour.empty()) {
    t->color_topic = colour.front();
    // The first hint that any topic's name contains decides.
    for (const char* hint : {"color", "rgb", "left", "cam0"}) {
      auto it = std::find_if(colour.begin(), colour.end(),
                             [&](const std::string& c) { return Contains(c, hint); });
      if (it != colour.end()) {
        t->color_topic = *it;
        break;
      }
    }
  }
}

}  // namespace

core::Status PickTopics(const BagReader& bag, Rosbag2Options* t,
                        const std::function<void(const std::string&)>& log) {
  auto say = [&](const std::string& line) {
    if (log) log(line);
  };
  const struct {
    std::string* topic;
    const char* type;
    const char* flag;
  } named[] = {{&t->color_topic, kImageType, "--color-topic"},
               {&t->depth_topic, kImageType, "--depth-topic"},
               {&t->right_topic, kImageType, "--right-topic"},
               {&t->camera_info_topic, kCameraInfoType, "--camera-info-topic"},
               {&t->right_camera_info_topic, kCameraInfoType, "--right-camera-info-topic"},
               {&t->odom_topic, kOdometryType, "--odom-topic"},
               {&t->imu_topic, kImuType, "--imu-topic"}};
  for (const auto& n : named) {
    if (!n.topic->empty()) EXOMAP_RETURN_IF_ERROR(CheckNamed(bag, *n.topic, n.type, n.flag));
  }
  const bool stereo_given = !t->right_topic.empty(), depth_given = !t->depth_topic.empty();
  PickImages(bag, t);
  // One source of depth: a given right topic means stereo, otherwise depth wins over a
  // right image that was only picked by name.
  if (stereo_given && !depth_given) t->depth_topic.clear();
  if (!stereo_given && !t->depth_topic.empty()) t->right_topic.clear();
  if (stereo_given && depth_given) {
    return core::InvalidArgument("give either --depth-topic or --right-topic, not both");
  }
  if (t->color_topic.empty()) {
    return core::NotFound(bag.description() + ": missing topic: no " + kImageType +
                          " topic for the colour image (--color-topic)");
  }
  if (t->depth_topic.empty() && t->right_topic.empty()) {
    return core::NotFound(bag.description() + ": missing topic: no depth image and no right " +
                          "stereo image (--depth-topic or --right-topic)");
  }
  const std::vector<std::string> infos = TopicsOfType(bag, kCameraInfoType);
  if (t->camera_info_topic.empty()) t->camera_info_topic = Closest(infos, t->color_topic);
  if (t->camera_info_topic.empty()) {
    return core::NotFound(bag.description() + ": missing topic: no " +
                          std::string(kCameraInfoType) + " topic (--camera-info-topic)");
  }
  if (!t->right_topic.empty() && t->right_camera_info_topic.empty()) {
    t->right_camera_info_topic = Closest(infos, t->right_topic);
    if (t->right_camera_info_topic == t->camera_info_topic) {
      return core::NotFound(bag.description() + ": missing topic: no camera info for the right " +
                            "image " + t->right_topic + " (--right-camera-info-topic)");
    }
  }
  const bool tf_frames = !t->odom_frame.empty() || !t->base_frame.empty();
  if (tf_frames && (t->odom_frame.empty() || t->base_frame.empty())) {
    return core::InvalidArgument("--odom-frame and --base-frame go together");
  }
  if (tf_frames && !t->odom_topic.empty()) {
    return core::InvalidArgument("give either --odom-topic or --odom-frame/--base-frame");
  }
  if (!tf_frames && t->odom_topic.empty()) {
    const auto odoms = TopicsOfType(bag, kOdometryType);
    if (odoms.empty()) {
      return core::NotFound(bag.description() + ": missing topic: no " +
                            std::string(kOdometryType) + " topic; for poses from /tf pass " +
                            "--odom-frame and --base-frame");
    }
    t->odom_topic = odoms.front();
  }
  if (t->imu_topic.empty()) {
    const auto imus = TopicsOfType(bag, kImuType);
    if (!imus.empty()) t->imu_topic = imus.front();
  }
  say("colour:      " + t->color_topic);
  if (!t->depth_topic.empty()) say("depth:       " + t->depth_topic);
  if (!t->right_topic.empty()) {
    say("right:       " + t->right_topic + " (depth from stereo)");
    say("right info:  " + t->right_camera_info_topic);
  }
  say("camera info: " + t->camera_info_topic);
  say(t->odom_topic.empty() ? "odometry:    /tf " + t->odom_frame + " -> " + t->base_frame
                            : "odometry:    " + t->odom_topic);
  say(t->imu_topic.empty() ? "imu:         none (gravity from the floor plane)"
                           : "imu:         " + t->imu_topic);
  return core::Status::Ok();
}

}  // namespace exomap::import
