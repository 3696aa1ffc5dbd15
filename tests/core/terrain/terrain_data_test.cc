// The overhang filter on real airborne scans with a ground-only reference (ISPRS filter
// test, terrain/ in the real-data folder, EXOMAP_DATA_DIR, see docs/benchmarks.md): the reference's ground points must survive; the test
// prints how many non-ground points survive too (roofs and canopy with no ground seen
// beneath them in the same cell are not overhangs to this filter). Skips without the data.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <unordered_map>

#include "core/io/pcd.h"
#include "core/terrain/overhang_filter.h"
#include "tests/missing_data.h"

namespace exomap::core::terrain {
namespace {

const std::filesystem::path kData = exomap::testing::RealData() / "terrain";

struct FloatKey {
  size_t operator()(const Eigen::Vector3f& p) const {
    size_t h = 0;
    for (int i = 0; i < 3; ++i) h = h * 1000003u ^ std::hash<float>()(p[i]);
    return h;
  }
};
struct FloatEq {
  bool operator()(const Eigen::Vector3f& a, const Eigen::Vector3f& b) const { return a == b; }
};
using PointCounts = std::unordered_map<Eigen::Vector3f, int, FloatKey, FloatEq>;

// UTM coordinates lose centimetres in float; shift them to a local origin first.
std::vector<Eigen::Vector3f> Local(const std::vector<Eigen::Vector3d>& cloud, const Eigen::Vector3d& origin) {
  std::vector<Eigen::Vector3f> local;
  for (const Eigen::Vector3d& p : cloud) local.push_back((p - origin).cast<float>());
  return local;
}

struct SampleResult {
  int64_t ground = 0, ground_kept = 0, other = 0, other_kept = 0;
};

SampleResult FilterSample(const std::string& name, const TerrainOptions& options) {
  const auto all = ReadPcd(kData / (name + ".pcd"));
  const auto ground = ReadPcd(kData / (name + "-ground.pcd"));
  EXPECT_TRUE(all.ok()) << all.status().ToString();
  EXPECT_TRUE(ground.ok()) << ground.status().ToString();
  if (!all.ok() || !ground.ok() || all->empty()) return {};
  const Eigen::Vector3d origin = (*all)[0].array().floor();
  PointCounts ground_left;
  for (const Eigen::Vector3f& p : Local(*ground, origin)) ground_left[p]++;
  SampleResult r;
  const std::vector<Eigen::Vector3f> local = Local(*all, origin);
  PointCounts is_ground = ground_left;
  for (const Eigen::Vector3f& p : local) {
    auto it = is_ground.find(p);
    if (it != is_ground.end() && it->second > 0) {
      it->second--;
      r.ground++;
    } else {
      r.other++;
    }
  }
  for (const Eigen::Vector3f& p : FilterOverhangs(local, options)) {
    auto it = ground_left.find(p);
    if (it != ground_left.end() && it->second > 0) {
      it->second--;
      r.ground_kept++;
    } else {
      r.other_kept++;
    }
  }
  return r;
}

TEST(TerrainDataTest, OverhangFilterKeepsTheGroundReference) {
  if (const auto missing = exomap::testing::MissingData({kData}); !missing.empty()) GTEST_SKIP() << missing;
  SampleResult total;
  for (const char* name : {"samp11-utm", "samp12-utm", "samp21-utm", "samp22-utm", "samp23-utm", "samp24-utm",
                           "samp31-utm", "samp41-utm", "samp42-utm", "samp51-utm", "samp52-utm", "samp53-utm",
                           "samp54-utm", "samp61-utm", "samp71-utm"}) {
    const SampleResult r = FilterSample(name, TerrainOptions());
    std::printf("%s: ground %lld kept %lld (%.2f %%), non-ground %lld kept %lld (%.1f %%)\n", name,
                static_cast<long long>(r.ground), static_cast<long long>(r.ground_kept),
                100.0 * r.ground_kept / std::max<int64_t>(r.ground, 1), static_cast<long long>(r.other),
                static_cast<long long>(r.other_kept), 100.0 * r.other_kept / std::max<int64_t>(r.other, 1));
    EXPECT_GT(r.ground, 0) << name << ": the reference must match points of the full scan";
    total.ground += r.ground;
    total.ground_kept += r.ground_kept;
    total.other += r.other;
    total.other_kept += r.other_kept;
  }
  std::printf("all: ground kept %.2f %%, non-ground kept %lld of %lld (%.1f %%)\n",
              100.0 * total.ground_kept / total.ground, static_cast<long long>(total.other_kept),
              static_cast<long long>(total.other), 100.0 * total.other_kept / total.other);
  EXPECT_GE(static_cast<double>(total.ground_kept) / total.ground, 0.99);
  // Sensitivity, for the record: a looser gap on the steepest sample.
  TerrainOptions loose;
  loose.height_gap = 0.5;
  const SampleResult steep = FilterSample("samp11-utm", loose);
  std::printf("samp11-utm, height_gap 0.5 m: ground kept %.2f %%, non-ground kept %.1f %%\n",
              100.0 * steep.ground_kept / std::max<int64_t>(steep.ground, 1),
              100.0 * steep.other_kept / std::max<int64_t>(steep.other, 1));
  EXPECT_LT(total.other_kept, total.other) << "some non-ground must go";
}

}  // namespace
}  // namespace exomap::core::terrain
