#include "core/eval/change_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/eval/point_index.h"

namespace exomap::core {
namespace {

// Points on a 1 cm grid over the square [x0, x0 + size] x [y0, y0 + size] at height z.
std::vector<Eigen::Vector3f> Patch(float x0, float y0, float size, float z = 0.5f) {
  std::vector<Eigen::Vector3f> points;
  for (float x = 0; x <= size + 1e-4f; x += 0.01f)
    for (float y = 0; y <= size + 1e-4f; y += 0.01f) points.push_back({x0 + x, y0 + y, z});
  return points;
}

// 5 cm voxel-like samples of the same square.
std::vector<Eigen::Vector3f> Voxels(float x0, float y0, float size, float z = 0.5f) {
  std::vector<Eigen::Vector3f> points;
  for (float x = 0.025f; x < size; x += 0.05f)
    for (float y = 0.025f; y < size; y += 0.05f) points.push_back({x0 + x, y0 + y, z});
  return points;
}

struct GroundTruth {
  std::vector<Eigen::Vector3f> points;
  std::vector<int32_t> labels;
  void Add(const std::vector<Eigen::Vector3f>& p, int32_t label) {
    points.insert(points.end(), p.begin(), p.end());
    labels.insert(labels.end(), p.size(), label);
  }
};

GroundTruth MovedObject() {  // removed at x = 0..0.5, added at x = 2..2.5
  GroundTruth gt;
  gt.Add(Patch(0, 0, 0.5f), kGroundTruthRemoved);
  gt.Add(Patch(2, 0, 0.5f), kGroundTruthAdded);
  return gt;
}

TEST(ChangeMetricsTest, PerfectDetectionScoresOne) {
  const GroundTruth gt = MovedObject();
  auto r = EvaluateChanges(Voxels(2, 0, 0.5f), Voxels(0, 0, 0.5f), gt.points, gt.labels);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_DOUBLE_EQ(r->all.precision, 1.0);
  EXPECT_DOUBLE_EQ(r->all.recall, 1.0);
  EXPECT_DOUBLE_EQ(r->all.f_score, 1.0);
  EXPECT_LT(r->all.chamfer, 0.025);
  EXPECT_EQ(r->all.detected, 200u);
}

TEST(ChangeMetricsTest, AQuarterOfTheObjectSeenLowersRecallNotPrecision) {
  const GroundTruth gt = MovedObject();
  auto r = EvaluateChanges(Voxels(2, 0, 0.25f), {}, gt.points, gt.labels);
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r->added.precision, 1.0);
  // The seen quarter plus the 5 cm rim around it: (0.225 + 0.05)^2 / 0.5^2 of the points.
  EXPECT_NEAR(r->added.coverage, 0.30, 0.03);
  EXPECT_EQ(r->removed.detected, 0u);
  EXPECT_DOUBLE_EQ(r->removed.coverage, 0.0);
  EXPECT_NEAR(r->all.coverage, r->added.coverage / 2, 0.01);
  // Without the map's unchanged points, recall is the coverage of the ground truth.
  EXPECT_FALSE(r->recall_over_map_points);
  EXPECT_DOUBLE_EQ(r->added.recall, r->added.coverage);
}

TEST(ChangeMetricsTest, UnobservedChangesAreNeitherFoundNorMissed) {
  // The current map saw a quarter of the new object and all of it was reported added; the
  // rest of the object was never observed, so the paper's recall is 1 while coverage is low.
  const GroundTruth gt = MovedObject();
  const UnchangedPoints unchanged{.before = {}, .after = Voxels(4, 0, 0.5f)};  // a static wall
  auto r = EvaluateChanges(Voxels(2, 0, 0.25f), {}, gt.points, gt.labels, {}, &unchanged);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->recall_over_map_points);
  EXPECT_EQ(r->added.false_negatives, 0u);
  EXPECT_DOUBLE_EQ(r->added.recall, 1.0);
  EXPECT_NEAR(r->added.coverage, 0.30, 0.03);
}

TEST(ChangeMetricsTest, ObservedButUnreportedChangesAreMissed) {
  // The current map holds the whole new object, only a quarter of it reported added: the
  // other three quarters are false negatives. The prior map still holds the removed object,
  // none of it reported removed.
  const GroundTruth gt = MovedObject();
  const auto reported = Voxels(2, 0, 0.25f);
  const UnchangedPoints unchanged{.before = Voxels(0, 0, 0.5f),
                                  .after = PointsNotIn(Voxels(2, 0, 0.5f), reported)};
  ASSERT_EQ(unchanged.after.size(), 100u - reported.size());
  auto r = EvaluateChanges(reported, {}, gt.points, gt.labels, {}, &unchanged);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->added.true_positives, reported.size());
  EXPECT_EQ(r->added.false_negatives, unchanged.after.size());
  EXPECT_DOUBLE_EQ(r->added.recall, 0.25);
  EXPECT_EQ(r->removed.false_negatives, 100u);
  EXPECT_DOUBLE_EQ(r->removed.recall, 0.0);
  EXPECT_DOUBLE_EQ(r->all.recall, 25.0 / 200.0);
}

TEST(ChangeMetricsTest, WrongKindAndNearbyFalseAlarmsCountAgainstPrecision) {
  const GroundTruth gt = MovedObject();
  // Added voxels reported where the object was removed, and a false blob 20 cm beside the
  // new place: both inside the change region, neither near ground truth of its kind.
  auto added = Voxels(0, 0, 0.5f);
  const auto beside = Voxels(2, 0.7f, 0.1f);
  added.insert(added.end(), beside.begin(), beside.end());
  auto r = EvaluateChanges(added, {}, gt.points, gt.labels);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->added.true_positives, 0u);
  EXPECT_EQ(r->added.detected, added.size());
  EXPECT_DOUBLE_EQ(r->added.precision, 0.0);
  EXPECT_GT(r->added.chamfer, 0.5);
}

TEST(ChangeMetricsTest, DetectionsFarFromAnyChangeAreLeftOut) {
  const GroundTruth gt = MovedObject();
  auto removed = Voxels(0, 0, 0.5f);
  const auto misaligned_wall = Voxels(5, 5, 0.5f);  // clean-up of a misaligned wall elsewhere
  removed.insert(removed.end(), misaligned_wall.begin(), misaligned_wall.end());
  auto r = EvaluateChanges({}, removed, gt.points, gt.labels);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->removed.outside_region, misaligned_wall.size());
  EXPECT_DOUBLE_EQ(r->removed.precision, 1.0);
}

TEST(ChangeMetricsTest, RejectsBadLabelsAndOptions) {
  GroundTruth gt = MovedObject();
  gt.labels[3] = 7;
  EXPECT_FALSE(EvaluateChanges({}, {}, gt.points, gt.labels).ok());
  gt.labels.pop_back();
  EXPECT_FALSE(EvaluateChanges({}, {}, gt.points, gt.labels).ok());
  const GroundTruth ok = MovedObject();
  EXPECT_FALSE(EvaluateChanges({}, {}, ok.points, ok.labels, {.threshold = 0}).ok());
}

TEST(PointIndexTest, NearestMatchesBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-2, 2);
  std::vector<Eigen::Vector3f> points(2000);
  for (auto& p : points) p = {u(rng), u(rng), u(rng)};
  const PointIndex index(points);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3f q(u(rng), u(rng), u(rng));
    double best = 1e9;
    for (const auto& p : points) best = std::min(best, double((p - q).norm()));
    ASSERT_NEAR(index.NearestDistance(q), best, 1e-6);
    ASSERT_NE(index.NearestPoint(q), nullptr);
    EXPECT_NEAR((*index.NearestPoint(q) - q).norm(), best, 1e-6);
    EXPECT_EQ(index.AnyWithin(q, best * 1.01), true);
    EXPECT_EQ(index.AnyWithin(q, best * 0.99), false);
  }
  EXPECT_TRUE(std::isinf(PointIndex({}).NearestDistance({0, 0, 0})));
  EXPECT_EQ(PointIndex({}).NearestPoint({0, 0, 0}), nullptr);
}

}  // namespace
}  // namespace exomap::core
