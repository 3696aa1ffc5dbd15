// What it costs to give a moved session its octree at new poses, per session of a real
// bundle: casting its rays on one thread (the baseline), casting on several (what a merge
// does now), and resampling the cast octree through a rigid correction (the alternative,
// MovedSessionMaps::kResample). Also checks that the casts agree byte for byte.
//   octree_cast_bench [--workers N] [--repeats R] BUNDLE_DIR...
// Prints one line per bundle: keyframes, points, the median seconds of each, the speed-up.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "client/bundle/bundle.h"
#include "core/change/change_detection.h"
#include "core/change/submap_placement.h"

namespace {

using namespace exomap;

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// The median seconds of `repeats` calls of `run`.
template <typename Run>
double MedianSeconds(int repeats, Run run) {
  std::vector<double> seconds;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    run();
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return Median(seconds);
}

// The session's scans at its own (odometry) poses.
std::vector<core::change::PlacedScan> ScansOf(const core::Session& session, size_t* points) {
  std::vector<core::change::PlacedScan> scans;
  *points = 0;
  for (const core::Keyframe& keyframe : session.keyframes) {
    for (const core::Vertex& vertex : session.header.vertices) {
      if (vertex.id != keyframe.vertex_id || keyframe.cloud.empty()) continue;
      scans.push_back(core::change::PlaceKeyframeScan(
          vertex.T_m_b, session.header.camera.T_base_camera, keyframe.cloud));
      *points += keyframe.cloud.size();
    }
  }
  return scans;
}

int Bench(const std::string& dir, int workers, int repeats) {
  core::StatusOr<core::Session> session = client::ReadBundle(dir);
  if (!session.ok()) {
    std::fprintf(stderr, "%s: %s\n", dir.c_str(), session.status().ToString().c_str());
    return 1;
  }
  size_t points = 0;
  const std::vector<core::change::PlacedScan> scans = ScansOf(*session, &points);
  const core::change::OctreeOptions options;
  std::string one_bytes, many_bytes;
  std::unique_ptr<octomap::OcTree> cast;
  const double one = MedianSeconds(repeats, [&] {
    cast = std::move(core::change::BuildSessionOctree(scans, options, 1)).value();
  });
  one_bytes = core::change::SerializeOctree(*cast);
  const double many = MedianSeconds(repeats, [&] {
    cast = std::move(core::change::BuildSessionOctree(scans, options, workers)).value();
  });
  many_bytes = core::change::SerializeOctree(*cast);
  // A loop closure's typical correction: 3 cm and half a degree.
  Eigen::Isometry3d T(Eigen::AngleAxisd(0.009, Eigen::Vector3d::UnitZ()));
  T.translation() = Eigen::Vector3d(0.03, -0.01, 0.0);
  const double resample =
      MedianSeconds(repeats, [&] { (void)core::change::TransformOctree(*cast, T); });
  std::printf(
      "%s: %zu scans, %zu points; cast 1 thread %.2f s, cast %d threads %.2f s (x%.2f), "
      "resample %.2f s; casts identical: %s\n",
      dir.c_str(), scans.size(), points, one, workers, many, one / many, resample,
      one_bytes == many_bytes ? "yes" : "NO");
  return one_bytes == many_bytes ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  int workers = 2, repeats = 3;
  std::vector<std::string> dirs;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--workers" && i + 1 < argc) {
      workers = std::atoi(argv[++i]);
    } else if (arg == "--repeats" && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr, "usage: octree_cast_bench [--workers N] [--repeats R] BUNDLE_DIR...\n");
      return 2;
    } else {
      dirs.push_back(arg);
    }
  }
  if (dirs.empty()) {
    std::fprintf(stderr, "usage: octree_cast_bench [--workers N] [--repeats R] BUNDLE_DIR...\n");
    return 2;
  }
  int failures = 0;
  for (const std::string& dir : dirs) failures += Bench(dir, workers, repeats);
  return failures ? 1 : 0;
}
