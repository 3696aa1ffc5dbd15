#include "core/eval/map_metrics.h"

#include <gtest/gtest.h>

namespace exomap::core {
namespace {

// A 1 cm grid of the floor square [0, 1]^2 at z = 0.
std::vector<Eigen::Vector3f> Floor() {
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i <= 100; ++i)
    for (int j = 0; j <= 100; ++j) points.push_back({0.01f * i, 0.01f * j, 0});
  return points;
}

TEST(MapMetricsTest, ReportsDistanceStatisticsOfMapPoints) {
  // 9 map points 2 cm above the floor and one 30 cm above it.
  std::vector<Eigen::Vector3f> map;
  for (int i = 0; i < 9; ++i) map.push_back({0.1f * i, 0.5f, 0.02f});
  map.push_back({0.5f, 0.5f, 0.3f});
  auto q = EvaluateMap(map, Floor(), {.crop_margin = 0.5});
  ASSERT_TRUE(q.ok()) << q.status().ToString();
  EXPECT_EQ(q->points, 10u);
  EXPECT_EQ(q->outside_ground_truth, 0u);
  EXPECT_NEAR(q->mean, (9 * 0.02 + 0.3) / 10, 1e-6);
  EXPECT_NEAR(q->median, 0.02, 1e-6);
  EXPECT_NEAR(q->max, 0.3, 1e-6);
  EXPECT_NEAR(q->p90, 0.02 + 0.1 * (0.3 - 0.02), 1e-6);  // between the 9th and 10th values
}

TEST(MapMetricsTest, PointsBeyondTheGroundTruthAreLeftOutAndCounted) {
  // The map reaches 3 m past the scanned floor: those points have nothing to be scored on.
  std::vector<Eigen::Vector3f> map = {{0.5f, 0.5f, 0.01f}, {0.2f, 0.8f, 0.03f}, {4, 0.5f, 0}};
  auto q = EvaluateMap(map, Floor());
  ASSERT_TRUE(q.ok());
  EXPECT_EQ(q->points, 2u);
  EXPECT_EQ(q->outside_ground_truth, 1u);
  EXPECT_NEAR(q->max, 0.03, 1e-6);
  auto all = EvaluateMap(map, Floor(), {.crop_margin = -1});
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->points, 3u);
  EXPECT_NEAR(all->max, 3.0, 1e-6);
  EXPECT_FALSE(EvaluateMap({{9, 9, 9}}, Floor()).ok()) << "nothing within the ground truth";
}

TEST(MapMetricsTest, RejectsEmptyClouds) {
  EXPECT_FALSE(EvaluateMap({}, Floor()).ok());
  EXPECT_FALSE(EvaluateMap(Floor(), {}).ok());
}

TEST(MapMetricsTest, QuantileInterpolates) {
  std::vector<double> v = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(Quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile(v, 1.0), 4);
  std::vector<double> empty;
  EXPECT_TRUE(std::isnan(Quantile(empty, 0.5)));
}

}  // namespace
}  // namespace exomap::core
