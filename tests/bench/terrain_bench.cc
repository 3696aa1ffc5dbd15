// Terrain stage on a building-sized cloud: the Willow Garage floor (58 x 47 m, 5 cm)
// extruded into occupied voxel centres (floor in free cells, 2.5 m walls in occupied
// cells, a ceiling over the free cells), cut into 8 x 8 m place clusters.
// Compares a full merged-map rebuild with a region update after a 2 x 2 m change.
//   build/bench/terrain_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "core/terrain/elevation_builder.h"
#include "core/terrain/merged_elevation.h"
#include "core/terrain/overhang_filter.h"
#include "tests/core/terrain/scene.h"
#include "tests/missing_data.h"

namespace exomap::core::terrain {
namespace {

const std::filesystem::path kWillow =
    exomap::testing::RealData() / "worlds/willow/willow-full-0.05.pgm";

struct Building {
  std::vector<Eigen::Vector3f> points;
  std::vector<PlaceCluster> clusters;
  Eigen::AlignedBox2d extent;
};

const Building& Willow() {
  static const Building building = [] {
    Building b;
    const cv::Mat map = cv::imread(kWillow.string(), cv::IMREAD_GRAYSCALE);
    if (map.empty()) return b;
    const double res = testing::kVoxel;
    for (int r = 0; r < map.rows; ++r)
      for (int c = 0; c < map.cols; ++c) {
        const uint8_t v = map.at<uint8_t>(r, c);
        const double x = c * res, y = (map.rows - 1 - r) * res;
        if (v < 100) {
          testing::AddBlock(b.points, x, x + res, y, y + res, 0.0, 2.5);
        } else if (v > 250) {
          testing::AddFloor(b.points, x, x + res, y, y + res);
          testing::AddPlate(b.points, x, x + res, y, y + res, 2.5);
        }
      }
    b.extent = Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(map.cols * res, map.rows * res));
    for (double x = 0; x < b.extent.max().x(); x += 8)
      for (double y = 0; y < b.extent.max().y(); y += 8) {
        PlaceCluster c;
        c.label = "room";
        c.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(x - 0.5, y - 0.5, -1), Eigen::Vector3d(x + 8.5, y + 8.5, 3.5));
        b.clusters.push_back(c);
      }
    return b;
  }();
  return building;
}

bool Missing(benchmark::State& state) {
  if (!Willow().points.empty()) return false;
  state.SkipWithError(("Willow map absent or unreadable: " + kWillow.string()).c_str());
  return true;
}

void BM_FilterOverhangs(benchmark::State& state) {
  if (Missing(state)) return;
  const auto& b = Willow();
  size_t kept = 0;
  for (auto _ : state) kept = FilterOverhangs(b.points, TerrainOptions()).size();
  state.counters["points"] = static_cast<double>(b.points.size());
  state.counters["kept"] = static_cast<double>(kept);
}
BENCHMARK(BM_FilterOverhangs)->Unit(benchmark::kMillisecond);

void BM_ElevationAndTraversability(benchmark::State& state) {
  if (Missing(state)) return;
  const auto& b = Willow();
  const TerrainOptions options;
  const auto ground = FilterOverhangs(b.points, options);
  const GridGeometry grid = AlignedGridCovering(b.extent, options.cell);
  for (auto _ : state) {
    ElevationMap map = BuildElevationMap(ground, grid);
    ComputeTraversability(map, options);
    benchmark::DoNotOptimize(map.traversability.data());
  }
  state.counters["cells"] = static_cast<double>(grid.cell_count());
}
BENCHMARK(BM_ElevationAndTraversability)->Unit(benchmark::kMillisecond);

void BM_Traversability(benchmark::State& state) {
  if (Missing(state)) return;
  const auto& b = Willow();
  const TerrainOptions options;
  ElevationMap map = BuildElevationMap(FilterOverhangs(b.points, options), AlignedGridCovering(b.extent, options.cell));
  for (auto _ : state) {
    ComputeTraversability(map, options);
    benchmark::DoNotOptimize(map.traversability.data());
  }
  state.counters["cells"] = static_cast<double>(map.grid.cell_count());
}
BENCHMARK(BM_Traversability)->Unit(benchmark::kMillisecond);

void BM_MergedFullRebuild(benchmark::State& state) {
  if (Missing(state)) return;
  const auto& b = Willow();
  ElevationBuildReport report;
  for (auto _ : state) {
    ElevationMap map = BuildMergedElevationMap(b.points, b.clusters, TerrainOptions(), &report);
    benchmark::DoNotOptimize(map.elevation.data());
  }
  state.counters["clusters"] = report.clusters_used;
  state.counters["cells"] = static_cast<double>(report.cells_written);
}
BENCHMARK(BM_MergedFullRebuild)->Unit(benchmark::kMillisecond);

// A 2 x 2 m box appears in the middle of the floor; only that region is recomputed.
void BM_MergedRegionUpdate(benchmark::State& state) {
  if (Missing(state)) return;
  const auto& b = Willow();
  const TerrainOptions options;
  const ElevationMap before = BuildMergedElevationMap(b.points, b.clusters, options);
  std::vector<Eigen::Vector3f> after = b.points;
  testing::AddBlock(after, 28, 30, 22, 24, 0.05, 0.6);
  const Eigen::AlignedBox3d changed(Eigen::Vector3d(28, 22, 0), Eigen::Vector3d(30, 24, 0.6));
  ElevationBuildReport report;
  for (auto _ : state) {
    state.PauseTiming();
    ElevationMap map = before;
    state.ResumeTiming();
    UpdateElevationRegion(map, after, changed, b.clusters, options, &report);
    benchmark::DoNotOptimize(map.elevation.data());
  }
  state.counters["cells"] = static_cast<double>(report.cells_written);
  state.counters["points_in"] = static_cast<double>(report.points_in);
}
BENCHMARK(BM_MergedRegionUpdate)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace exomap::core::terrain

BENCHMARK_MAIN();
