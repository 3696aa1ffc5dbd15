#include "core/change/change_detection.h"

#include <gtest/gtest.h>

#include <memory>

#include "tests/core/change/box_scene.h"

namespace exomap::core::change {
namespace {

using testing::Box;
using testing::Crate;
using testing::DistanceToBox;
using testing::Room;
using testing::ScanBoxes;

// Scans the room (+ furniture) from two sensor positions 1 m above the floor.
std::unique_ptr<octomap::OcTree> ScanRoom(const std::vector<Box>& scene, double cx = 0,
                                          double cy = 0) {
  std::vector<PlacedScan> scans = {ScanBoxes(scene, {cx - 1.0, cy - 1.5, 1.0}),
                                   ScanBoxes(scene, {cx + 1.0, cy - 1.5, 1.0})};
  auto tree = BuildSessionOctree(scans, OctreeOptions{});
  EXPECT_TRUE(tree.ok()) << tree.status().ToString();
  return std::move(tree).value();
}

std::vector<Box> RoomWith(const Box& crate) {
  auto scene = Room(0, 0);
  scene.push_back(crate);
  return scene;
}

bool Occupied(const octomap::OcTree& tree, const Eigen::Vector3f& p) {
  const octomap::OcTreeNode* node = tree.search(p.x(), p.y(), p.z());
  return node && tree.isNodeOccupied(node);
}

bool Known(const octomap::OcTree& tree, const Eigen::Vector3f& p) {
  return tree.search(p.x(), p.y(), p.z()) != nullptr;
}

// One prior and one current session, built once for the suite (ray casting is slow).
class MovedCrateTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    prior_ = ScanRoom(RoomWith(before_)).release();
    current_ = ScanRoom(RoomWith(after_)).release();
    auto result = DetectChanges(prior_, *current_, ChangeOptions{});
    ASSERT_TRUE(result.ok()) << result.status().ToString();
    result_ = new ChangeResult(std::move(result).value());
  }
  static void TearDownTestSuite() {
    delete prior_;
    delete current_;
    delete result_;
  }
  static inline const Box before_ = Crate(-1.0, 1.0);
  static inline const Box after_ = Crate(1.2, 1.0);
  static inline octomap::OcTree* prior_ = nullptr;
  static inline octomap::OcTree* current_ = nullptr;
  static inline ChangeResult* result_ = nullptr;
};

TEST_F(MovedCrateTest, RemovedVoxelsLieWhereTheCrateWas) {
  const auto removed = OccupiedVoxelCenters(*result_->removed);
  ASSERT_GT(removed.size(), 50u);  // the crate's visible faces are several hundred voxels
  for (const auto& p : removed) EXPECT_LT(DistanceToBox(before_, p), 0.08) << p.transpose();
  EXPECT_EQ(removed.size(), result_->counts.removed);
}

TEST_F(MovedCrateTest, AddedVoxelsLieWhereTheCrateIs) {
  const auto added = OccupiedVoxelCenters(*result_->added);
  ASSERT_GT(added.size(), 50u);
  for (const auto& p : added) EXPECT_LT(DistanceToBox(after_, p), 0.08) << p.transpose();
  EXPECT_EQ(added.size(), result_->counts.added);
}

// Whether `tree` has an occupied voxel among the 26 neighbours of the voxel at p (or itself).
bool OccupiedNextTo(const octomap::OcTree& tree, const Eigen::Vector3f& p) {
  const float r = static_cast<float>(tree.getResolution());
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz)
        if (Occupied(tree, p + r * Eigen::Vector3f(dx, dy, dz))) return true;
  return false;
}

TEST_F(MovedCrateTest, MostOfTheOldCrateSurfaceIsRemoved) {
  // The crate's voxels the prior saw, that the current session saw free, and not next to a
  // surface the current session still sees (the floor under the crate's foot, by default
  // not reported: ChangeOptions::surface_tolerance_voxels).
  size_t comparable = 0, next_to_a_surface = 0;
  for (const auto& p : OccupiedVoxelCenters(*prior_)) {
    if (DistanceToBox(before_, p) < 0.03 && Known(*current_, p) && !Occupied(*current_, p)) {
      ++(OccupiedNextTo(*current_, p) ? next_to_a_surface : comparable);
    }
  }
  ASSERT_GT(comparable, 0u);
  EXPECT_LT(next_to_a_surface, comparable / 2) << "only the crate's foot touches the floor";
  // The blob filter drops the fringe where the new session's rays only grazed the old faces.
  EXPECT_GT(result_->counts.removed, comparable * 8 / 10)
      << "filtered " << result_->counts.removed_filtered << " compared "
      << result_->counts.compared_occupied;
  EXPECT_LE(result_->counts.removed, comparable + next_to_a_surface / 4)
      << "the crate's foot next to the floor is not reported";
}

TEST_F(MovedCrateTest, SurfaceToleranceZeroAlsoReportsTheFootOfTheCrate) {
  ChangeOptions every_voxel;
  every_voxel.surface_tolerance_voxels = 0;
  auto all = DetectChanges(prior_, *current_, every_voxel);
  ASSERT_TRUE(all.ok());
  EXPECT_GT(all->counts.removed, result_->counts.removed);
  EXPECT_GT(all->counts.added, result_->counts.added);
  // The lifelong map does not depend on what is reported.
  EXPECT_EQ(all->counts.lifelong_occupied, result_->counts.lifelong_occupied);
}

TEST_F(MovedCrateTest, LifelongFollowsEquationsTwoAndThree) {
  const auto& lifelong = *result_->lifelong;
  // Eq. 2: removed voxels leave the prior; eq. 3: the current session's view replaces them.
  for (const auto& p : OccupiedVoxelCenters(*result_->removed)) EXPECT_FALSE(Occupied(lifelong, p));
  // Occupied overwrites free: every occupied voxel of O_c, and of O_p unless O_c saw it
  // free, stays.
  for (const auto& p : OccupiedVoxelCenters(*current_)) ASSERT_TRUE(Occupied(lifelong, p));
  for (const auto& p : OccupiedVoxelCenters(*prior_)) {
    const octomap::OcTreeNode* seen = current_->search(p.x(), p.y(), p.z());
    const bool seen_free = seen != nullptr && !current_->isNodeOccupied(seen);
    if (!seen_free) ASSERT_TRUE(Occupied(lifelong, p)) << p.transpose();
  }
  // Nothing appears that neither session saw as occupied.
  for (const auto& p : OccupiedVoxelCenters(lifelong)) {
    ASSERT_TRUE(Occupied(*current_, p) || Occupied(*prior_, p)) << p.transpose();
  }
  EXPECT_EQ(OccupiedVoxelCenters(lifelong).size(), result_->counts.lifelong_occupied);
}

TEST(ChangeDetectionTest, SessionElsewhereRemovesNothing) {
  auto prior = ScanRoom(RoomWith(Crate(-1.0, 1.0)));
  auto elsewhere = ScanRoom(Room(20, 0), 20, 0);  // another room, never looking at the first
  auto result = DetectChanges(prior.get(), *elsewhere, ChangeOptions{.min_blob_voxels = 1});
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result->counts.removed, 0u);
  EXPECT_EQ(result->counts.added, 0u);
  for (const auto& p : OccupiedVoxelCenters(*prior)) ASSERT_TRUE(Occupied(*result->lifelong, p));
  for (const auto& p : OccupiedVoxelCenters(*elsewhere))
    ASSERT_TRUE(Occupied(*result->lifelong, p));
}

TEST(ChangeDetectionTest, WallOnlyThePriorSawIsKept) {
  // The prior saw the room's west half; the current session stands behind a partition
  // in the east half and cannot see the west wall.
  auto scene = Room(0, 0);
  auto prior = BuildSessionOctree({ScanBoxes(scene, {-2.0, 0, 1.0})}, OctreeOptions{});
  scene.push_back(Box(Eigen::Vector3d(0.5, -3, 0), Eigen::Vector3d(0.6, 3, 2.5)));  // partition
  auto current = BuildSessionOctree({ScanBoxes(scene, {2.0, 0, 1.0})}, OctreeOptions{});
  ASSERT_TRUE(prior.ok() && current.ok());
  auto result = DetectChanges(prior->get(), **current, ChangeOptions{});
  ASSERT_TRUE(result.ok());
  for (const auto& p : OccupiedVoxelCenters(**prior)) {
    if (p.x() < -2.9) ASSERT_TRUE(Occupied(*result->lifelong, p)) << p.transpose();
  }
  for (const auto& p : OccupiedVoxelCenters(*result->removed)) EXPECT_GT(p.x(), 0.4);
}

// A tree whose voxels in [0, n)^3 (in voxels of `res`) are free except `occupied_keys`.
std::unique_ptr<octomap::OcTree> Block(int n, const std::vector<Eigen::Vector3i>& occupied) {
  auto tree = std::make_unique<octomap::OcTree>(0.05);
  const auto center = [&](int i) { return 0.025 + 0.05 * i; };
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z)
        tree->setNodeValue(center(x), center(y), center(z), tree->getClampingThresMinLog());
  for (const auto& v : occupied)
    tree->setNodeValue(center(v.x()), center(v.y()), center(v.z()), tree->getClampingThresMaxLog());
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

TEST(ChangeDetectionTest, BlobFilterDropsSpecklesFromTheReportButNotFromTheMap) {
  std::vector<Eigen::Vector3i> blob;
  for (int x = 2; x < 5; ++x)
    for (int y = 2; y < 5; ++y) blob.push_back({x, y, 3});  // 9 connected voxels
  auto prior_voxels = blob;
  prior_voxels.push_back({12, 12, 12});  // an isolated speckle
  auto prior = Block(16, prior_voxels);
  auto current = Block(16, {});
  auto filtered = DetectChanges(prior.get(), *current, ChangeOptions{.min_blob_voxels = 8});
  auto unfiltered = DetectChanges(prior.get(), *current, ChangeOptions{.min_blob_voxels = 1});
  ASSERT_TRUE(filtered.ok() && unfiltered.ok());
  EXPECT_EQ(unfiltered->counts.removed, 10u);
  EXPECT_EQ(filtered->counts.removed, 9u);
  EXPECT_EQ(filtered->counts.removed_filtered, 1u);
  const Eigen::Vector3f speckle(0.625, 0.625, 0.625);
  // Seen free now: gone from the lifelong map either way, so removed objects leave no
  // remnants, although a speckle is too small to report as a change.
  EXPECT_FALSE(Occupied(*filtered->lifelong, speckle));
  EXPECT_FALSE(Occupied(*unfiltered->lifelong, speckle));
}

TEST(ChangeDetectionTest, AddedNeedsPriorFreeNotUnknown) {
  auto prior = Block(8, {});  // knows [0, 0.4)^3
  auto current = Block(16, {{2, 2, 2}, {3, 2, 2}, {12, 12, 12}, {13, 12, 12}});
  auto result = DetectChanges(prior.get(), *current, ChangeOptions{.min_blob_voxels = 1});
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result->counts.added, 2u);  // the voxels at 12 were unknown to the prior
  EXPECT_TRUE(Occupied(*result->added, {0.125, 0.125, 0.125}));
  EXPECT_TRUE(Occupied(*result->lifelong, {0.625, 0.625, 0.625}));
}

TEST(ChangeDetectionTest, EvidenceThresholdsIgnoreWeaklyFreeVoxels) {
  std::vector<Eigen::Vector3i> blob;
  for (int x = 2; x < 5; ++x)
    for (int y = 2; y < 5; ++y) blob.push_back({x, y, 3});
  auto prior = Block(8, blob);
  auto current = Block(8, {});
  for (const auto& v : blob) {  // seen free by a single ray only: p = 0.4
    current->setNodeValue(0.025 + 0.05 * v.x(), 0.025 + 0.05 * v.y(), 0.025 + 0.05 * v.z(),
                          octomap::logodds(0.4));
  }
  auto lenient = DetectChanges(prior.get(), *current, ChangeOptions{});
  auto strict = DetectChanges(prior.get(), *current, ChangeOptions{.max_free_probability = 0.25});
  ASSERT_TRUE(lenient.ok() && strict.ok());
  EXPECT_EQ(lenient->counts.removed, 9u);
  EXPECT_EQ(strict->counts.removed, 0u);
  EXPECT_FALSE(DetectChanges(prior.get(), *current,
                             ChangeOptions{.min_occupied_probability = 0.4,
                                           .max_free_probability = 0.6})
                   .ok());
}

TEST(ChangeDetectionTest, FirstSessionBecomesTheLifelongMap) {
  auto current = Block(8, {{1, 1, 1}, {4, 4, 4}});
  auto result = DetectChanges(nullptr, *current, ChangeOptions{});
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result->counts.removed + result->counts.added, 0u);
  EXPECT_EQ(result->counts.lifelong_occupied, 2u);
  EXPECT_EQ(ExportBinaryOctree(*result->lifelong), ExportBinaryOctree(*current));
}

TEST(ChangeDetectionTest, RejectsDifferentResolutionsAndBadOptions) {
  octomap::OcTree coarse(0.1), fine(0.05);
  coarse.updateNode(0.0, 0.0, 0.0, true);
  EXPECT_FALSE(DetectChanges(&coarse, fine, ChangeOptions{}).ok());
  EXPECT_FALSE(DetectChanges(nullptr, fine, ChangeOptions{.min_blob_voxels = 0}).ok());
  ChangeOptions negative_tolerance;
  negative_tolerance.surface_tolerance_voxels = -1;
  EXPECT_FALSE(DetectChanges(nullptr, fine, negative_tolerance).ok());
  EXPECT_FALSE(BuildSessionOctree({}, OctreeOptions{.resolution = 0}).ok());
}

// Casting on several threads must give the tree one thread gives, byte for byte: the
// merge's layers, their stored blobs and the byte-identical exports depend on it. Nine
// overlapping scans (more than one batch of updates), with rays that reach max_range.
TEST(BuildSessionOctreeTest, WorkersGiveTheSameTreeByteForByte) {
  std::vector<Box> scene = RoomWith(Crate(0.3, 0.9));
  std::vector<PlacedScan> scans;
  for (int i = 0; i < 9; ++i) scans.push_back(ScanBoxes(scene, {-1.5 + 0.35 * i, -1.4, 1.0}));
  OctreeOptions short_rays;
  short_rays.max_range = 2.5;
  for (const OctreeOptions& options : {OctreeOptions{}, short_rays}) {
    auto one = BuildSessionOctree(scans, options, 1);
    ASSERT_TRUE(one.ok());
    for (int workers : {2}) {
      auto many = BuildSessionOctree(scans, options, workers);
      ASSERT_TRUE(many.ok());
      EXPECT_EQ(SerializeOctree(**many), SerializeOctree(**one)) << workers << " workers";
    }
  }
  // And the one-thread tree is the one OctoMap's own insertion gives.
  octomap::OcTree reference(0.05);
  for (const PlacedScan& scan : scans) {
    octomap::Pointcloud cloud;
    for (const auto& p : scan.points) cloud.push_back(p.x(), p.y(), p.z());
    reference.insertPointCloud(cloud, octomap::point3d(scan.origin.x(), scan.origin.y(),
                                                       scan.origin.z()),
                               5.0, /*lazy_eval=*/true, /*discretize=*/true);
  }
  reference.updateInnerOccupancy();
  reference.prune();
  auto one = BuildSessionOctree(scans, OctreeOptions{}, 1);
  EXPECT_EQ(SerializeOctree(**one), SerializeOctree(reference));
}

TEST(ChangeDetectionTest, ReplayEqualsStepByStepUpdates) {
  auto s1 = ScanRoom(RoomWith(Crate(-1.0, 1.0)));
  auto s2 = ScanRoom(RoomWith(Crate(1.2, 1.0)));
  auto s3 = ScanRoom(RoomWith(Crate(0.0, 1.5)));
  auto step1 = DetectChanges(nullptr, *s1, {});
  auto step2 = DetectChanges(step1->lifelong.get(), *s2, {});
  auto step3 = DetectChanges(step2->lifelong.get(), *s3, {});
  auto replay = ReplayLifelong(nullptr, {s1.get(), s2.get(), s3.get()}, {});
  auto partial = ReplayLifelong(step1->lifelong.get(), {s2.get(), s3.get()}, {});
  ASSERT_TRUE(step3.ok() && replay.ok() && partial.ok());
  EXPECT_EQ(ExportBinaryOctree(*replay->lifelong), ExportBinaryOctree(*step3->lifelong));
  EXPECT_EQ(ExportBinaryOctree(*partial->lifelong), ExportBinaryOctree(*step3->lifelong));
  EXPECT_EQ(replay->counts.removed, step3->counts.removed);
  EXPECT_FALSE(ReplayLifelong(nullptr, {}, {}).ok());
}

}  // namespace
}  // namespace exomap::core::change

namespace exomap::core::change {
namespace {

// A 3 x 3 column of `height` voxels, occupied, in a tree that knows nothing else.
std::unique_ptr<octomap::OcTree> BoxColumn(int height) {
  auto tree = std::make_unique<octomap::OcTree>(0.05);
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      for (int z = 0; z < height; ++z)
        tree->setNodeValue(0.025 + 0.05 * x, 0.025 + 0.05 * y, 0.025 + 0.05 * z,
                           tree->getClampingThresMaxLog());
  tree->updateInnerOccupancy();
  return tree;
}

TEST(ChangeDetectionTest, TheUnseenTopOfARemovedBoxGoesWithIt) {
  auto prior = BoxColumn(12);  // a 60 cm box
  auto current = std::make_unique<octomap::OcTree>(0.05);
  for (int x = 0; x < 3; ++x)  // the new session sees only its lower 20 cm free
    for (int y = 0; y < 3; ++y)
      for (int z = 0; z < 4; ++z)
        current->setNodeValue(0.025 + 0.05 * x, 0.025 + 0.05 * y, 0.025 + 0.05 * z,
                              current->getClampingThresMinLog());
  current->updateInnerOccupancy();
  const Eigen::Vector3f top(0.075f, 0.075f, 0.575f);

  auto whole = DetectChanges(prior.get(), *current, ChangeOptions{});
  ASSERT_TRUE(whole.ok());
  EXPECT_EQ(whole->counts.removed, 3u * 3u * 12u);
  EXPECT_FALSE(Occupied(*whole->lifelong, top)) << "no floating remnant of the box";

  auto plain = DetectChanges(prior.get(), *current, ChangeOptions{.remove_resting_on_removed = false});
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(plain->counts.removed, 3u * 3u * 4u);
  EXPECT_TRUE(Occupied(*plain->lifelong, top)) << "the plain rule keeps what O_c never saw";
}

}  // namespace
}  // namespace exomap::core::change
