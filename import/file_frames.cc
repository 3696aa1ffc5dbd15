#include "import/file_frames.h"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "import/keyframe_selection.h"
#include "import/session_builder.h"

namespace exomap::import {
namespace {

namespace fs = std::filesystem;
using Listing = std::vector<std::pair<double, fs::path>>;

bool ParseTime(const std::string& stem, double* t) {
  auto [ptr, ec] = std::from_chars(stem.data(), stem.data() + stem.size(), *t);
  if (stem.empty() || ec != std::errc() || ptr != stem.data() + stem.size()) return false;
  if (*t > 1e12) *t *= 1e-9;  // nanoseconds (EuRoC file names)
  return true;
}

bool IsImage(const fs::path& p) {
  const std::string e = p.extension().string();
  return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".pgm" || e == ".ppm" || e == ".tif" ||
         e == ".tiff";
}

core::Status CheckIncreasing(const Listing& list, const std::string& source) {
  for (size_t i = 1; i < list.size(); ++i) {
    if (!(list[i].first > list[i - 1].first)) {
      return core::InvalidArgument(source + ": timestamps out of order at entry " +
                                   std::to_string(i + 1) + " (" + list[i].second.string() + ")");
    }
  }
  return core::Status::Ok();
}

}  // namespace

core::StatusOr<Listing> ListTumFile(const fs::path& list) {
  std::ifstream in(list);
  if (!in) return core::NotFound(list.string() + ": cannot open");
  Listing out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double t;
    std::string file;
    if (!(fields >> t >> file)) {
      return core::InvalidArgument(list.string() + ":" + std::to_string(line_no) +
                                   ": expected 'timestamp filename'");
    }
    out.emplace_back(t, list.parent_path() / file);
  }
  EXOMAP_RETURN_IF_ERROR(CheckIncreasing(out, list.string()));
  return out;
}

core::StatusOr<Listing> ListImageFolder(const fs::path& dir, bool allow_untimed) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return core::NotFound(dir.string() + ": not a folder");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && IsImage(e.path())) files.push_back(e.path());
  }
  if (files.empty()) return core::NotFound(dir.string() + ": no image files");
  Listing out;
  bool timed = true;
  for (const fs::path& f : files) {
    double t;
    timed = timed && ParseTime(f.stem().string(), &t);
    out.emplace_back(t, f);
  }
  if (!timed && !allow_untimed) {
    return core::InvalidArgument(dir.string() + ": image names are not timestamps");
  }
  std::sort(out.begin(), out.end());
  return out;
}

int NearestIndex(const std::vector<double>& times, double t, double max_dt) {
  auto it = std::lower_bound(times.begin(), times.end(), t);
  int best = -1;
  double best_dt = max_dt;
  for (auto c : {it, it == times.begin() ? it : std::prev(it)}) {
    if (c != times.end() && std::abs(*c - t) <= best_dt) {
      best = int(c - times.begin());
      best_dt = std::abs(*c - t);
    }
  }
  return best;
}

std::optional<Eigen::Isometry3d> PoseNear(const std::vector<core::StampedPose>& trajectory,
                                          double t, double max_dt) {
  std::vector<double> times;
  times.reserve(trajectory.size());
  for (const auto& p : trajectory) times.push_back(p.t);
  const int i = NearestIndex(times, t, max_dt);
  if (i < 0) return std::nullopt;
  return trajectory[i].pose.ToIsometry();
}

core::StatusOr<core::Session> ImportFileFrames(
    const std::vector<FileFrame>& frames,
    const std::function<std::optional<Eigen::Isometry3d>(const FileFrame&)>& T_m_b,
    const FrameRectifier& rectifier, double depth_scale, const std::string& device,
    const std::string& id_text, const ImportOptions& options) {
  SessionBuilder builder(options, rectifier.camera(), device, id_text);
  KeyframeSelector selector(options.keyframes);
  const int n = int(frames.size());
  const int last = options.last_frame > 0 ? std::min(options.last_frame, n) : n;
  int no_pose = 0;
  for (int i = std::max(1, options.first_frame) - 1; i < last; ++i) {
    if (options.progress) options.progress(i + 1, last);
    const FileFrame& f = frames[i];
    const auto pose = T_m_b(f);
    if (!pose) {
      ++no_pose;
      continue;
    }
    if (!selector.Offer(f.t, *pose)) continue;
    cv::Mat color = cv::imread(f.color.string(), cv::IMREAD_UNCHANGED);
    if (color.empty()) return core::InvalidArgument(f.color.string() + ": cannot read the image");
    if (color.depth() != CV_8U) {
      return core::InvalidArgument(f.color.string() + ": colour images must be 8-bit");
    }
    if (color.channels() == 4) cv::cvtColor(color, color, cv::COLOR_BGRA2BGR);
    const int second_flags = rectifier.stereo() ? cv::IMREAD_GRAYSCALE : cv::IMREAD_UNCHANGED;
    cv::Mat second = cv::imread(f.second.string(), second_flags);
    if (second.empty()) return core::InvalidArgument(f.second.string() + ": cannot read the image");
    if (!rectifier.stereo()) {
      if (second.type() != CV_16UC1) {
        return core::InvalidArgument(f.second.string() + ": depth must be 16-bit single channel");
      }
      second.convertTo(second, CV_32F, 1.0 / depth_scale);
    }
    KeyframeInput in;
    in.timestamp = f.t;
    in.T_m_b = *pose;
    core::Status s = rectifier.Apply(color, second, &in.color, &in.depth, &in.right);
    if (!s.ok()) return core::Status(s.code(), f.color.string() + ": " + s.message());
    EXOMAP_RETURN_IF_ERROR(builder.Add(in));
  }
  if (options.log) {
    options.log("frames: " + std::to_string(n) + " images, " + std::to_string(builder.keyframes()) +
                " keyframes; skipped " + std::to_string(no_pose) + " without a pose");
  }
  return builder.Finish();
}

}  // namespace exomap::import
