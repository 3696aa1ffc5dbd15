#include <gtest/gtest.h>

#include <cmath>

#include "core/change/change_detection.h"

namespace exomap::core::change {
namespace {

std::unique_ptr<octomap::OcTree> SmallTree() {
  std::vector<PlacedScan> scans(1);
  scans[0].origin = {0, 0, 1};
  for (int i = -20; i <= 20; ++i)
    for (int j = 0; j < 20; ++j) scans[0].points.push_back({2.0f, 0.05f * i, 0.05f * j});
  auto tree = BuildSessionOctree(scans, OctreeOptions{});
  EXPECT_TRUE(tree.ok());
  return std::move(tree).value();
}

TEST(OctreeIoTest, SerialisedTreeKeepsItsLogOdds) {
  auto tree = SmallTree();
  auto back = DeserializeOctree(SerializeOctree(*tree));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_TRUE(**back == *tree);
  const octomap::OcTreeNode* a = tree->search(1.0, 0.0, 0.75);
  const octomap::OcTreeNode* b = (*back)->search(1.0, 0.0, 0.75);
  ASSERT_TRUE(a && b);
  EXPECT_FLOAT_EQ(a->getLogOdds(), b->getLogOdds());
}

TEST(OctreeIoTest, RejectsBytesThatAreNoOctree) {
  EXPECT_FALSE(DeserializeOctree("not an octree").ok());
  EXPECT_FALSE(DeserializeOctree("").ok());
}

TEST(OctreeIoTest, BinaryExportIsDeterministicAndLeavesTheTreeAlone) {
  auto tree = SmallTree();
  const size_t size_before = tree->size();
  const std::string first = ExportBinaryOctree(*tree);
  EXPECT_EQ(tree->size(), size_before);
  EXPECT_EQ(first, ExportBinaryOctree(*tree));
  auto copy = DeserializeOctree(SerializeOctree(*tree));
  ASSERT_TRUE(copy.ok());
  EXPECT_EQ(first, ExportBinaryOctree(**copy));
}

// liboctomap's own readers and writeBinaryConst print "Reading octree type OcTree",
// "Done (N nodes)" and " done." on stderr, which landed in exomapd's log on every GetChanges.
TEST(OctreeIoTest, ReadingAndWritingPrintNothingAndABtReadsBackAsTheSameMap) {
  auto tree = SmallTree();
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  const std::string bt = ExportBinaryOctree(*tree);
  auto from_ot = DeserializeOctree(SerializeOctree(*tree));
  auto from_bt = DeserializeOctree(bt);
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(out + err, "");
  ASSERT_TRUE(from_ot.ok()) << from_ot.status().ToString();
  ASSERT_TRUE(from_bt.ok()) << from_bt.status().ToString();
  EXPECT_EQ(OccupiedVoxelCenters(**from_bt), OccupiedVoxelCenters(*tree));
  EXPECT_EQ(ExportBinaryOctree(**from_bt), bt);
}

TEST(OctreeIoTest, TruncatedOrForeignOctreeBytesAreRefusedSilently) {
  const std::string ot = SerializeOctree(*SmallTree());
  ::testing::internal::CaptureStderr();
  EXPECT_FALSE(DeserializeOctree(ot.substr(0, ot.size() / 2)).ok());
  EXPECT_FALSE(DeserializeOctree(ot.substr(0, ot.find("data"))).ok());
  std::string color = ot;
  color.replace(color.find("id OcTree"), 9, "id ColorOcTree");
  auto foreign = DeserializeOctree(color);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  ASSERT_FALSE(foreign.ok());
  EXPECT_EQ(foreign.status().message(), "octree bytes hold a ColorOcTree, expected an OcTree");
}

TEST(OctreeIoTest, OccupiedCentersExpandPrunedLeaves) {
  octomap::OcTree tree(0.05);
  for (int x = 0; x < 2; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 2; ++z)
        tree.setNodeValue(0.025 + 0.05 * x, 0.025 + 0.05 * y, 0.025 + 0.05 * z,
                          tree.getClampingThresMaxLog());
  tree.prune();
  ASSERT_EQ(tree.getNumLeafNodes(), 1u);  // the 8 voxels collapsed into one leaf
  const auto centers = OccupiedVoxelCenters(tree);
  ASSERT_EQ(centers.size(), 8u);
  for (const auto& c : centers) {
    for (int a = 0; a < 3; ++a) {
      const double offset = c[a] - 0.025;
      EXPECT_NEAR(offset, std::round(offset / 0.05) * 0.05, 1e-5);
      EXPECT_TRUE(c[a] > 0 && c[a] < 0.1);
    }
  }
}

TEST(OctreeIoTest, BuildMarksHitsOccupiedAndRaysFree) {
  auto tree = SmallTree();
  const octomap::OcTreeNode* wall = tree->search(2.0, 0.0, 0.5);
  const octomap::OcTreeNode* air = tree->search(1.0, 0.0, 0.75);
  const octomap::OcTreeNode* behind = tree->search(2.5, 0.0, 0.5);
  ASSERT_TRUE(wall && air);
  EXPECT_TRUE(tree->isNodeOccupied(wall));
  EXPECT_FALSE(tree->isNodeOccupied(air));
  EXPECT_EQ(behind, nullptr);
}

TEST(OctreeIoTest, PlaceKeyframeScanPutsTheRayOriginAtTheCamera) {
  Pose map_base;
  map_base.translation = {1, 2, 0};
  map_base.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  Pose base_camera;
  base_camera.translation = {0.5, 0, 1.0};
  const PlacedScan scan = PlaceKeyframeScan(map_base, base_camera, {{1, 0, 0}});
  EXPECT_TRUE(scan.origin.isApprox(Eigen::Vector3d(1, 2.5, 1.0), 1e-9));
  ASSERT_EQ(scan.points.size(), 1u);
  EXPECT_TRUE(scan.points[0].isApprox(Eigen::Vector3f(1, 3, 0), 1e-6f));
}

MapState TwoSessions(double shift, double yaw) {
  MapState state;
  state.sessions = {"a", "b"};
  for (int i = 0; i < 3; ++i) {
    Pose p;
    p.translation = {double(i), 0, 0};
    state.poses[{"a", i}] = p;
    p.translation.x() += shift;
    p.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    state.poses[{"b", i}] = p;
  }
  return state;
}

TEST(SessionsMovedTest, ReportsSessionsBeyondHalfAVoxel) {
  const MapState before = TwoSessions(0, 0);
  EXPECT_TRUE(SessionsMoved(before, TwoSessions(0.01, 0)).empty());
  EXPECT_EQ(SessionsMoved(before, TwoSessions(0.05, 0)), std::vector<std::string>{"b"});
  // 1 degree at 5 m is 8.7 cm.
  EXPECT_EQ(SessionsMoved(before, TwoSessions(0, M_PI / 180)), std::vector<std::string>{"b"});
  MapState with_new = TwoSessions(0.2, 0);
  with_new.sessions.push_back("c");
  with_new.poses[{"c", 0}] = Pose{};
  EXPECT_EQ(SessionsMoved(TwoSessions(0.2, 0), with_new), std::vector<std::string>{});
  MapState fewer = before;
  fewer.poses.erase({"a", 1});
  EXPECT_EQ(SessionsMoved(before, fewer), std::vector<std::string>{"a"});
}

}  // namespace
}  // namespace exomap::core::change
