// `exomap bundle import rosbag2`: two passes over the bag. The first (rosbag2_scan.h) reads
// poses, calibration and image stamps and picks the keyframes; the second streams the image
// topics and turns each keyframe's images into a bundle keyframe as soon as it is complete.

#include <algorithm>
#include <deque>
#include <map>

#include "import/frame_rectifier.h"
#include "import/image_conversion.h"
#include "import/importers.h"
#include "import/keyframe_selection.h"
#include "import/rosbag2_scan.h"
#include "import/session_builder.h"
#include "import/topic_picking.h"

namespace exomap::import {
namespace {

// One chosen keyframe: which messages make it and, once streamed, their images.
struct PlannedKeyframe {
  int64_t color_index = -1, second_index = -1;  // second: the depth or the right image
  OdometrySample pose;
  cv::Mat color, second;
};

// The index of the stamp nearest t within tolerance, or -1.
int64_t Nearest(const std::vector<int64_t>& stamps, int64_t t, int64_t tolerance) {
  auto it = std::lower_bound(stamps.begin(), stamps.end(), t);
  int64_t best = -1, best_dt = tolerance + 1;
  for (auto c : {it, it == stamps.begin() ? it : std::prev(it)}) {
    if (c == stamps.end()) continue;
    const int64_t dt = std::llabs(*c - t);
    if (dt < best_dt) best = c - stamps.begin(), best_dt = dt;
  }
  return best;
}

void Log(const ImportOptions& o, const std::string& line) {
  if (o.log) o.log(line);
}

// A camera frame's pose in the base frame from TF; else, for the colour camera only, the
// optical mount at the base origin (logged).
core::StatusOr<Eigen::Isometry3d> CameraInBase(const BagScan& scan, const std::string& base,
                                               const std::string& camera, bool may_assume,
                                               const ImportOptions& o) {
  const int64_t t = scan.color_stamps.empty() ? 0 : scan.color_stamps.front();
  auto T = scan.tf.Lookup(base, camera, t, int64_t{1} << 62);
  if (T.ok() || !may_assume) return T;
  Log(o, "camera mount: " + T.status().message() + "; assuming the camera sits at the base " +
             "origin looking along its x axis");
  Eigen::Matrix3d R;  // optical frame (x right, y down, z forward) in the base frame
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.linear() = R;
  return mount;
}

cv::Matx33d Matx(const std::array<double, 9>& k) {
  return cv::Matx33d(k[0], k[1], k[2], k[3], k[4], k[5], k[6], k[7], k[8]);
}

core::StatusOr<FrameRectifier> MakeRectifier(const BagScan& scan, const Rosbag2Options& t,
                                             const ImportOptions& o) {
  const std::string base = BaseFrame(scan, t);
  const RosCameraInfo& info = *scan.info;
  auto left = CameraInBase(scan, base, scan.color_frame, t.right_topic.empty(), o);
  if (!left.ok()) return left.status();
  if (t.right_topic.empty()) {
    return FrameRectifier::ForRgbd(int(info.width), int(info.height), info.k.data(), info.d, *left);
  }
  auto right = CameraInBase(scan, base, scan.right_frame, false, o);
  if (!right.ok()) {
    return core::Status(
        right.status().code(),
        "stereo needs both cameras' poses in the base frame: " + right.status().message());
  }
  core::registration::StereoCalibration rig;
  rig.width = int(info.width);
  rig.height = int(info.height);
  rig.K_left = Matx(info.k);
  rig.K_right = Matx(scan.right_info->k);
  rig.dist_left = cv::Mat(info.d, true).reshape(1, 1);
  rig.dist_right = cv::Mat(scan.right_info->d, true).reshape(1, 1);
  rig.T_base_left = *left;
  rig.T_base_right = *right;
  core::registration::StereoDepthOptions sgbm;
  sgbm.max_depth = o.cloud.max_depth;
  return FrameRectifier::ForStereo(rig, sgbm);
}

// Chooses the keyframes from the colour stamps, the poses and the depth / right stamps.
std::deque<PlannedKeyframe> PlanKeyframes(const BagScan& scan, const Rosbag2Options& t,
                                          const ImportOptions& o) {
  const std::vector<int64_t>& seconds =
      t.right_topic.empty() ? scan.depth_stamps : scan.right_stamps;
  const int64_t tolerance = std::llround(t.sync_tolerance * 1e9);
  KeyframeSelector selector(o.keyframes);
  std::deque<PlannedKeyframe> plan;
  int no_pose = 0, no_second = 0;
  const int64_t n = static_cast<int64_t>(scan.color_stamps.size());
  const int64_t last = o.last_frame > 0 ? std::min<int64_t>(o.last_frame, n) : n;
  for (int64_t i = std::max(1, o.first_frame) - 1; i < last; ++i) {
    const int64_t stamp = scan.color_stamps[i];
    auto pose = PoseAt(scan, t, stamp);
    if (!pose.ok()) {
      ++no_pose;
      continue;
    }
    const int64_t second = Nearest(seconds, stamp, tolerance);
    if (second < 0) {
      ++no_second;
      continue;
    }
    if (!selector.Offer(stamp * 1e-9, pose->pose.ToIsometry())) continue;
    PlannedKeyframe k;
    k.color_index = i;
    k.second_index = second;
    k.pose = *pose;
    plan.push_back(std::move(k));
  }
  Log(o, "frames: " + std::to_string(n) + " colour images, " + std::to_string(plan.size()) +
             " keyframes; skipped " + std::to_string(no_pose) + " without a pose and " +
             std::to_string(no_second) + " without a " +
             (t.right_topic.empty() ? "depth" : "right") + " image within " +
             std::to_string(int(t.sync_tolerance * 1000)) + " ms");
  return plan;
}

class KeyframeStreamer {
 public:
  KeyframeStreamer(const Rosbag2Options& t, const ImportOptions& o, const FrameRectifier& rect,
                   std::deque<PlannedKeyframe> plan, SessionBuilder* builder, const BagReader& bag)
      : t_(t), o_(o), rect_(rect), plan_(std::move(plan)), builder_(builder), bag_(bag) {
    for (size_t i = 0; i < plan_.size(); ++i) {
      by_color_[plan_[i].color_index].push_back(i);
      by_second_[plan_[i].second_index].push_back(i);
    }
  }

  core::Status Visit(const BagMessage& m) {
    const bool is_color = m.topic->name == t_.color_topic;
    if (is_color && o_.progress) o_.progress(int(m.index + 1), int(m.topic->message_count));
    const auto& wanted = is_color ? by_color_ : by_second_;
    auto it = wanted.find(m.index);
    if (it == wanted.end()) return core::Status::Ok();
    auto image = DecodeImage(m.data);
    if (!image.ok()) return At(m, image.status());
    const bool is_depth = !is_color && t_.right_topic.empty();
    auto mat = is_depth ? DepthImage(*image) : ColorImage(*image);
    if (!mat.ok()) return At(m, mat.status());
    for (size_t slot : it->second) {
      (is_color ? plan_[slot].color : plan_[slot].second) = *mat;
    }
    return Flush(m);
  }

  // Hands every complete keyframe at the front of the plan to the builder, in time order.
  core::Status Flush(const BagMessage& m) {
    while (done_ < plan_.size() && !plan_[done_].color.empty() && !plan_[done_].second.empty()) {
      PlannedKeyframe& k = plan_[done_];
      KeyframeInput in;
      in.timestamp = k.pose.stamp_ns * 1e-9;
      in.T_m_b = k.pose.pose.ToIsometry();
      in.pose_covariance = k.pose.covariance;
      core::Status s = rect_.Apply(k.color, k.second, &in.color, &in.depth, &in.right);
      if (!s.ok()) return At(m, s);
      EXOMAP_RETURN_IF_ERROR(builder_->Add(in));
      k.color.release();
      k.second.release();
      ++done_;
    }
    return core::Status::Ok();
  }

  bool complete() const { return done_ == plan_.size(); }

 private:
  core::Status At(const BagMessage& m, const core::Status& s) const {
    return core::Status(s.code(), bag_.description() + ": topic " + m.topic->name + " message " +
                                      std::to_string(m.index) + ": " + s.message());
  }

  const Rosbag2Options& t_;
  const ImportOptions& o_;
  const FrameRectifier& rect_;
  std::deque<PlannedKeyframe> plan_;
  SessionBuilder* builder_;
  const BagReader& bag_;
  std::map<int64_t, std::vector<size_t>> by_color_, by_second_;
  size_t done_ = 0;
};

// IMU specific force in the odometry frame, for the gravity check.
void AddImu(const BagScan& scan, const Rosbag2Options& t, const ImportOptions& o,
            SessionBuilder* builder) {
  if (scan.imu.empty()) return;
  auto mount =
      scan.tf.Lookup(BaseFrame(scan, t), scan.imu_frame, scan.imu.front().first, int64_t{1} << 62);
  Eigen::Matrix3d R_b_imu = Eigen::Matrix3d::Identity();
  if (mount.ok()) {
    R_b_imu = mount->rotation();
  } else {
    Log(o, "imu: no tf from the base to '" + scan.imu_frame +
               "'; taking the IMU as aligned "
               "with the base");
  }
  for (const auto& [stamp, f] : scan.imu) {
    auto pose = PoseAt(scan, t, stamp);
    if (pose.ok()) builder->AddImuSample(pose->pose.rotation * (R_b_imu * f));
  }
}

}  // namespace

core::StatusOr<core::Session> ImportRosbag2(const std::filesystem::path& path,
                                            const Rosbag2Options& given,
                                            const ImportOptions& options) {
  auto bag = OpenBag(path);
  if (!bag.ok()) return bag.status();
  Rosbag2Options t = given;
  EXOMAP_RETURN_IF_ERROR(PickTopics(**bag, &t, options.log));
  auto scan = ScanBag(**bag, t);
  if (!scan.ok()) return scan.status();
  auto rectifier = MakeRectifier(*scan, t, options);
  if (!rectifier.ok()) return rectifier.status();
  std::deque<PlannedKeyframe> plan = PlanKeyframes(*scan, t, options);
  ImportOptions o = options;
  if (o.name.empty()) o.name = path.filename().string();
  SessionBuilder builder(o, rectifier->camera(), "rosbag2 " + t.color_topic,
                         "rosbag2|" + std::filesystem::absolute(path).string() + "|" +
                             t.color_topic + "|" + std::to_string(o.first_frame) + ":" +
                             std::to_string(o.last_frame));
  KeyframeStreamer streamer(t, options, *rectifier, std::move(plan), &builder, **bag);
  std::set<std::string> images = {t.color_topic,
                                  t.right_topic.empty() ? t.depth_topic : t.right_topic};
  EXOMAP_RETURN_IF_ERROR(
      (*bag)->Read(images, [&](const BagMessage& m) { return streamer.Visit(m); }));
  if (!streamer.complete()) {
    return core::Internal((*bag)->description() + ": the second pass missed planned images");
  }
  AddImu(*scan, t, options, &builder);
  return builder.Finish();
}

}  // namespace exomap::import
