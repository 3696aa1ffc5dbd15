// A session's octree moved by a rigid correction must be the octree its rays would give at
// the moved poses, within a voxel; and the correction must be recognised as rigid only when
// it is.

#include "core/change/submap_placement.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <set>

#include "core/change/octree_voxels.h"
#include "tests/core/change/box_scene.h"
#include "tests/core/change/octree_compare.h"

namespace exomap::core::change {
namespace {

using testing::Crate;
using testing::FractionWithinOneVoxel;
using testing::OccupiedKeys;
using testing::Room;
using testing::ScanBoxes;

std::vector<testing::Box> Furnished() {
  std::vector<testing::Box> boxes = Room(0, 0);
  boxes.push_back(Crate(1.2, 0.8));
  boxes.push_back(Crate(-1.0, -1.5));
  return boxes;
}

std::vector<PlacedScan> Scans() {
  const std::vector<testing::Box> boxes = Furnished();
  return {ScanBoxes(boxes, {-1.5, 0.5, 1.0}, 1.5), ScanBoxes(boxes, {1.0, -1.0, 1.2}, 1.5)};
}

// The scans as a sensor moved by T would have taken them.
std::vector<PlacedScan> Moved(const std::vector<PlacedScan>& scans, const Eigen::Isometry3d& T) {
  std::vector<PlacedScan> moved;
  for (const PlacedScan& scan : scans) {
    PlacedScan& m = moved.emplace_back();
    m.origin = T * scan.origin;
    for (const Eigen::Vector3f& p : scan.points)
      m.points.push_back((T * p.cast<double>()).cast<float>());
  }
  return moved;
}

std::unique_ptr<octomap::OcTree> Build(const std::vector<PlacedScan>& scans) {
  auto tree = BuildSessionOctree(scans, {});
  EXPECT_TRUE(tree.ok());
  return std::move(tree).value();
}

size_t KnownLeafVoxels(const octomap::OcTree& tree) {
  size_t n = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    n += size_t{1} << (3 * (tree.getTreeDepth() - it.getDepth()));
  }
  return n;
}

TEST(TransformOctreeTest, WholeVoxelShiftMovesEveryVoxelExactly) {
  const auto source = Build(Scans());
  const Eigen::Isometry3d T(Eigen::Translation3d(0.10, -0.05, 0.0));  // 2 and -1 voxels
  const auto moved = TransformOctree(*source, T);
  std::set<std::array<int, 3>> expected, got;
  for (const octomap::OcTreeKey& k : OccupiedKeys(*source))
    expected.insert({k[0] + 2, k[1] - 1, k[2]});
  for (const octomap::OcTreeKey& k : OccupiedKeys(*moved)) got.insert({k[0], k[1], k[2]});
  EXPECT_EQ(got, expected);
  EXPECT_EQ(KnownLeafVoxels(*moved), KnownLeafVoxels(*source)) << "free space moves too";
}

TEST(TransformOctreeTest, IdentityIsACopy) {
  const auto source = Build(Scans());
  const auto copy = TransformOctree(*source, Eigen::Isometry3d::Identity());
  EXPECT_EQ(SerializeOctree(*copy), SerializeOctree(*source));
}

TEST(TransformOctreeTest, SmallRotationMatchesTheRaysCastAtTheMovedPoses) {
  const std::vector<PlacedScan> scans = Scans();
  const Eigen::Isometry3d T = Eigen::Translation3d(0.03, 0.02, -0.01) *
                              Eigen::AngleAxisd(0.6 * M_PI / 180, Eigen::Vector3d::UnitZ());
  const auto resampled = TransformOctree(*Build(scans), T);
  const auto recast = Build(Moved(scans, T));
  const octomap::KeySet a = OccupiedKeys(*resampled), b = OccupiedKeys(*recast);
  EXPECT_GT(FractionWithinOneVoxel(a, b), 0.99);
  EXPECT_GT(FractionWithinOneVoxel(b, a), 0.99);
  EXPECT_NEAR(double(a.size()) / b.size(), 1.0, 0.02);
  EXPECT_NEAR(double(KnownLeafVoxels(*resampled)) / KnownLeafVoxels(*recast), 1.0, 0.03);
  // Space no ray reached stays unknown.
  EXPECT_EQ(resampled->search(8.0, 8.0, 1.0), nullptr);
}

TEST(WarpOctreeTest, EachPieceMovesTheVoxelsNearestToIt) {
  // Two keyframes in two rooms 10 m apart; the merge moves the second one 15 cm (three
  // voxels) across its room and leaves the first where it was.
  std::vector<testing::Box> boxes = Room(0, 0);
  for (const testing::Box& b : Room(10, 0)) boxes.push_back(b);
  boxes.push_back(Crate(11.0, 1.0));
  const std::vector<PlacedScan> scans = {ScanBoxes(boxes, {0.5, 0.5, 1.0}, 1.5),
                                         ScanBoxes(boxes, {10.5, -0.5, 1.0}, 1.5)};
  std::map<int64_t, Pose> built, now;
  for (int i = 0; i < 2; ++i) built[i].translation = scans[i].origin;
  now = built;
  const Eigen::Isometry3d shift(Eigen::Translation3d(0.0, 0.15, 0.0));
  now[1].translation = shift * now[1].translation;
  const auto correction = EstimatePiecewiseCorrection(built, now, 1, 5.0);
  ASSERT_TRUE(correction.has_value());
  ASSERT_EQ(correction->transforms.size(), 2u);
  EXPECT_LT(correction->worst_residual, 1e-9) << "each piece is rigid";
  const auto source = Build(scans);
  const octomap::KeySet truth = OccupiedKeys(*Build({scans[0], Moved({scans[1]}, shift)[0]}));
  const octomap::KeySet warped = OccupiedKeys(*WarpOctree(*source, *correction));
  EXPECT_GT(FractionWithinOneVoxel(warped, truth), 0.99);
  EXPECT_GT(FractionWithinOneVoxel(truth, warped), 0.99);
  // One rigid correction for both (their mean) leaves both rooms 7.5 cm off.
  const auto rigid = EstimateRigidCorrection(built, now, 5.0);
  EXPECT_GT(rigid->worst_residual, 0.07);
  const octomap::KeySet moved = OccupiedKeys(*TransformOctree(*source, rigid->T));
  EXPECT_LT(FractionWithinOneVoxel(moved, truth), 0.95) << "the walls across the shift are off";
}

TEST(WarpOctreeTest, PiecesTakeConsecutiveVerticesAndTheRemainder) {
  std::map<int64_t, Pose> poses;
  for (int i = 0; i < 23; ++i) poses[i].translation.x() = i;
  const auto c = EstimatePiecewiseCorrection(poses, poses, 10, 5.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_TRUE(c->identity);
  ASSERT_EQ(c->transforms.size(), 2u) << "23 vertices: 10, then the remaining 13";
  EXPECT_EQ(c->piece_of_anchor[9], 0);
  EXPECT_EQ(c->piece_of_anchor[10], 1);
  EXPECT_EQ(c->piece_of_anchor[22], 1);
  EXPECT_EQ(EstimatePiecewiseCorrection(poses, poses, 30, 5.0)->transforms.size(), 1u);
  EXPECT_FALSE(EstimatePiecewiseCorrection(poses, poses, 0, 5.0).has_value());
}

std::map<int64_t, Pose> Trajectory() {
  std::map<int64_t, Pose> poses;
  for (int i = 0; i < 6; ++i) {
    Pose p;
    p.translation = Eigen::Vector3d(0.5 * i, 0.1 * i * i, 1.0);
    p.rotation = Eigen::AngleAxisd(0.2 * i, Eigen::Vector3d::UnitZ());
    poses[10 + i] = p;
  }
  return poses;
}

std::map<int64_t, Pose> Apply(const Eigen::Isometry3d& T, const std::map<int64_t, Pose>& poses) {
  std::map<int64_t, Pose> out;
  for (const auto& [id, p] : poses) out[id] = Pose::FromIsometry(T * p.ToIsometry());
  return out;
}

TEST(RigidCorrectionTest, RecoversARigidMoveWithNoResidual) {
  const Eigen::Isometry3d T = Eigen::Translation3d(0.3, -0.2, 0.05) *
                              Eigen::AngleAxisd(0.05, Eigen::Vector3d(0.1, 0.2, 1).normalized());
  const auto c = EstimateRigidCorrection(Trajectory(), Apply(T, Trajectory()), 5.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_FALSE(c->identity);
  EXPECT_LT(c->worst_residual, 1e-9);
  EXPECT_TRUE(c->T.isApprox(T, 1e-9));
}

TEST(RigidCorrectionTest, SamePosesAreTheIdentity) {
  const auto c = EstimateRigidCorrection(Trajectory(), Trajectory(), 5.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_TRUE(c->identity);
}

TEST(RigidCorrectionTest, ABentSessionLeavesAResidual) {
  std::map<int64_t, Pose> bent = Trajectory();
  bent[15].translation.y() += 0.2;  // the last vertex pulled sideways by a loop closure
  const auto c = EstimateRigidCorrection(Trajectory(), bent, 5.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_GT(c->worst_residual, 0.1);
}

TEST(RigidCorrectionTest, DifferentVerticesCannotBeCompared) {
  std::map<int64_t, Pose> fewer = Trajectory();
  fewer.erase(12);
  EXPECT_FALSE(EstimateRigidCorrection(Trajectory(), fewer, 5.0).has_value());
  EXPECT_FALSE(EstimateRigidCorrection({}, {}, 5.0).has_value());
}

}  // namespace
}  // namespace exomap::core::change
