#include "import/rosbag2_scan.h"

#include <algorithm>

namespace exomap::import {
namespace {

constexpr int64_t kPoseToleranceNs = 50000000;  // 50 ms beyond the first / last pose
constexpr size_t kMaxImuSamples = 200000;

// The stamp of a message: its header's, or the bag's log time when the header has none.
int64_t StampOf(const RosHeader& h, const BagMessage& m) {
  return h.StampNs() != 0 ? h.StampNs() : m.log_time_ns;
}

core::Status AtMessage(const BagReader& bag, const BagMessage& m, const core::Status& s) {
  return core::Status(s.code(), bag.description() + ": topic " + m.topic->name + " message " +
                                    std::to_string(m.index) + ": " + s.message());
}

std::optional<core::Matrix6d> Covariance(const std::array<double, 36>& c) {
  core::Matrix6d m;
  bool any = false;
  for (int i = 0; i < 36; ++i) {
    m(i / 6, i % 6) = c[i];
    any = any || c[i] != 0;
  }
  if (!any) return std::nullopt;
  return m;
}

class Scanner {
 public:
  Scanner(BagReader& bag, const Rosbag2Options& topics) : bag_(bag), t_(topics) {}

  core::Status Visit(const BagMessage& m) {
    core::Status s = Handle(m);
    return s.ok() ? s : AtMessage(bag_, m, s);
  }
  BagScan& scan() { return scan_; }

 private:
  core::Status Handle(const BagMessage& m) {
    const std::string& topic = m.topic->name;
    if (topic == t_.color_topic || topic == t_.depth_topic || topic == t_.right_topic) {
      auto h = DecodeLeadingHeader(m.data);
      if (!h.ok()) return h.status();
      auto& stamps = topic == t_.color_topic   ? scan_.color_stamps
                     : topic == t_.depth_topic ? scan_.depth_stamps
                                               : scan_.right_stamps;
      stamps.push_back(StampOf(*h, m));
      if (topic == t_.color_topic && scan_.color_frame.empty()) scan_.color_frame = h->frame_id;
      if (topic == t_.right_topic && scan_.right_frame.empty()) scan_.right_frame = h->frame_id;
    }
    if (topic == t_.camera_info_topic && !scan_.info) return Info(m, &scan_.info);
    if (topic == t_.right_camera_info_topic && !scan_.right_info) return Info(m, &scan_.right_info);
    if (topic == t_.odom_topic) return Odometry(m);
    if (topic == "/tf" || topic == "/tf_static") {
      auto tf = DecodeTfMessage(m.data);
      if (!tf.ok()) return tf.status();
      scan_.tf.Add(*tf, topic == "/tf_static");
    }
    if (topic == t_.imu_topic) {
      auto imu = DecodeImu(m.data);
      if (!imu.ok()) return imu.status();
      if (scan_.imu.size() < kMaxImuSamples) {
        scan_.imu.emplace_back(StampOf(imu->header, m), imu->linear_acceleration);
      }
      scan_.imu_frame = imu->header.frame_id;
    }
    return core::Status::Ok();
  }

  core::Status Info(const BagMessage& m, std::optional<RosCameraInfo>* out) {
    auto info = DecodeCameraInfo(m.data);
    if (!info.ok()) return info.status();
    *out = std::move(*info);
    return core::Status::Ok();
  }

  core::Status Odometry(const BagMessage& m) {
    auto odom = DecodeOdometry(m.data);
    if (!odom.ok()) return odom.status();
    OdometrySample s{StampOf(odom->header, m), odom->pose, Covariance(odom->pose_covariance)};
    if (!scan_.odometry.empty() && s.stamp_ns <= scan_.odometry.back().stamp_ns) {
      return core::InvalidArgument("timestamps out of order: header stamp " +
                                   std::to_string(s.stamp_ns) + " ns is not after the previous " +
                                   std::to_string(scan_.odometry.back().stamp_ns) + " ns");
    }
    if (scan_.odometry.empty()) {
      scan_.odometry_frame = odom->header.frame_id;
      scan_.odometry_child = odom->child_frame_id;
    }
    scan_.odometry.push_back(s);
    return core::Status::Ok();
  }

  BagReader& bag_;
  const Rosbag2Options& t_;
  BagScan scan_;
};

}  // namespace

core::StatusOr<BagScan> ScanBag(BagReader& bag, const Rosbag2Options& topics) {
  std::set<std::string> wanted;
  for (const std::string* t :
       {&topics.color_topic, &topics.depth_topic, &topics.right_topic, &topics.camera_info_topic,
        &topics.right_camera_info_topic, &topics.odom_topic, &topics.imu_topic}) {
    if (!t->empty()) wanted.insert(*t);
  }
  for (const char* tf : {"/tf", "/tf_static"}) {
    if (bag.FindTopic(tf)) wanted.insert(tf);
  }
  Scanner scanner(bag, topics);
  EXOMAP_RETURN_IF_ERROR(bag.Read(wanted, [&](const BagMessage& m) { return scanner.Visit(m); }));
  BagScan& scan = scanner.scan();
  const std::string where = bag.description() + ": ";
  if (!scan.info) {
    return core::NotFound(where + "topic " + topics.camera_info_topic + " has no message");
  }
  if (!topics.right_topic.empty() && !scan.right_info) {
    return core::NotFound(where + "topic " + topics.right_camera_info_topic + " has no message");
  }
  if (!topics.odom_topic.empty() && scan.odometry.empty()) {
    return core::NotFound(where + "topic " + topics.odom_topic + " has no message");
  }
  return std::move(scan);
}

std::string BaseFrame(const BagScan& scan, const Rosbag2Options& topics) {
  return topics.base_frame.empty() ? scan.odometry_child : topics.base_frame;
}

core::StatusOr<OdometrySample> PoseAt(const BagScan& scan, const Rosbag2Options& topics,
                                      int64_t t_ns) {
  if (topics.odom_topic.empty()) {
    auto T = scan.tf.Lookup(topics.odom_frame, topics.base_frame, t_ns, kPoseToleranceNs);
    if (!T.ok()) return T.status();
    OdometrySample s;
    s.stamp_ns = t_ns;
    s.pose.translation = T->translation();
    s.pose.rotation = Eigen::Quaterniond(T->rotation());
    return s;
  }
  const auto& odo = scan.odometry;
  auto after = std::lower_bound(odo.begin(), odo.end(), t_ns,
                                [](const OdometrySample& s, int64_t t) { return s.stamp_ns < t; });
  if (after == odo.end() || after == odo.begin() || after->stamp_ns == t_ns) {
    const OdometrySample& nearest = after == odo.end() ? odo.back() : *after;
    if (std::llabs(nearest.stamp_ns - t_ns) > kPoseToleranceNs) {
      return core::NotFound("no odometry within 50 ms of t=" + std::to_string(t_ns) + " ns");
    }
    return nearest;
  }
  const OdometrySample& a = *std::prev(after);
  const OdometrySample& b = *after;
  const double f = double(t_ns - a.stamp_ns) / double(b.stamp_ns - a.stamp_ns);
  OdometrySample s;
  s.stamp_ns = t_ns;
  const Eigen::Isometry3d T = Interpolate(a.pose, b.pose, f);
  s.pose.translation = T.translation();
  s.pose.rotation = Eigen::Quaterniond(T.rotation());
  s.covariance = f < 0.5 ? a.covariance : b.covariance;
  return s;
}

}  // namespace exomap::import
