// The merged elevation map: clusters combine into one grid, and a region update after a
// merge gives exactly what a full rebuild gives.

#include "core/terrain/merged_elevation.h"

#include <gtest/gtest.h>

#include "core/terrain/elevation_builder.h"
#include "core/terrain/grid_lattice.h"
#include "tests/core/terrain/scene.h"

namespace exomap::core::terrain {
namespace {

using testing::AddBlock;
using testing::AddFloor;
using testing::AddPlate;

PlaceCluster ClusterOver(const std::string& label, double x0, double y0, double x1, double y1) {
  PlaceCluster c;
  c.label = label;
  c.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(x0, y0, -1), Eigen::Vector3d(x1, y1, 3));
  return c;
}

// Two rooms with a ceiling, a table and a doorway between them.
std::vector<Eigen::Vector3f> Building() {
  std::vector<Eigen::Vector3f> cloud;
  AddFloor(cloud, 0, 10, 0, 5);
  AddPlate(cloud, 0, 10, 0, 5, 2.5);
  AddBlock(cloud, 5, 5.1, 0, 2, 0.05, 2.5);
  AddBlock(cloud, 5, 5.1, 3, 5, 0.05, 2.5);
  AddBlock(cloud, 5, 5.1, 2, 3, 2.0, 2.5);
  AddPlate(cloud, 1, 2, 1, 2, 0.75);
  AddBlock(cloud, 1, 1.05, 1, 1.05, 0.05, 0.75);
  return cloud;
}

std::vector<PlaceCluster> Rooms() {
  return {ClusterOver("room_a", -0.1, -0.1, 5.5, 5.1), ClusterOver("room_b", 4.8, -0.1, 10.1, 5.1)};
}

// Expects `a` and `b` to agree on every cell of the lattice that either holds, reading
// cells missing from one grid as unknown.
void ExpectSameCells(const ElevationMap& a, const ElevationMap& b) {
  ASSERT_EQ(a.grid.resolution, b.grid.resolution);
  Eigen::AlignedBox2d both;
  for (const ElevationMap* m : {&a, &b}) {
    both.extend(m->grid.CenterOf(0, 0));
    both.extend(m->grid.CenterOf(m->grid.width - 1, m->grid.height - 1));
  }
  const GridGeometry common = AlignedGridCovering(both, a.grid.resolution);
  const ElevationMap ra = ResampleToGrid(a, common), rb = ResampleToGrid(b, common);
  int64_t differing = 0;
  for (int64_t i = 0; i < common.cell_count(); ++i) {
    const bool same_e = (std::isnan(ra.elevation[i]) && std::isnan(rb.elevation[i])) || ra.elevation[i] == rb.elevation[i];
    const bool same_t = (std::isnan(ra.traversability[i]) && std::isnan(rb.traversability[i])) ||
                        ra.traversability[i] == rb.traversability[i];
    if (!same_e || !same_t) ++differing;
  }
  EXPECT_EQ(differing, 0) << "of " << common.cell_count() << " cells";
}

TEST(MergedElevationTest, ClustersSeeFloorNotCeilingAndDoorwayIsOpen) {
  TerrainOptions options;
  ElevationBuildReport report;
  const ElevationMap map = BuildMergedElevationMap(Building(), Rooms(), options, &report);
  EXPECT_EQ(report.clusters_used, 2);
  EXPECT_LT(report.points_kept, report.points_in);
  auto at = [&map](double x, double y) {
    const Eigen::Vector2i c = map.grid.CellOf(x, y);
    return std::pair(map.elevation[map.grid.Index(c.x(), c.y())], map.traversability[map.grid.Index(c.x(), c.y())]);
  };
  EXPECT_NEAR(at(3, 3).first, 0.025f, 1e-5);
  EXPECT_FLOAT_EQ(at(3, 3).second, 1.0f);
  EXPECT_NEAR(at(1.5, 1.5).first, 0.025f, 1e-5) << "table top";
  EXPECT_NEAR(at(5.05, 2.5).first, 0.025f, 1e-5) << "doorway under its lintel";
  EXPECT_FLOAT_EQ(at(5.05, 2.5).second, 1.0f) << "the doorway's middle is 0.5 m from both jambs";
  EXPECT_FLOAT_EQ(at(5.05, 1.0).second, 0.0f) << "wall";
}

// The traversability of the cell holding (x, y) in `map`, and its elevation.
std::pair<float, float> ElevationAndTraversabilityAt(const ElevationMap& map, double x, double y) {
  const Eigen::Vector2i c = map.grid.CellOf(x, y);
  const int64_t i = map.grid.Index(c.x(), c.y());
  return {map.elevation[i], map.traversability[i]};
}

TEST(MergedElevationTest, AnObjectSeenOnlyAtItsFootLeavesTheFloorBesideItWalkable) {
  // A 2 m side of a chair or box that the cameras saw only up to 0.35 m (or the lower rim
  // of a removed box that a later walk did not see free), standing on the floor: its cells
  // hold one floor voxel and six face voxels. Their mean (0.175 m) is 0.15 m above the floor,
  // no obstacle by the 0.16 m rule but a step as high as the exoskeleton can take, which
  // closed every cell within a stride: the planner found no way along a walked path 0.3 m
  // beside it.
  std::vector<Eigen::Vector3f> cloud;
  AddFloor(cloud, 0, 3, 0, 2);
  AddBlock(cloud, 1.5, 1.55, 0.0, 2.0, 0.05, 0.35);
  const ElevationMap map = BuildMergedElevationMap(cloud, {}, TerrainOptions());
  const auto [face_elevation, face_t] = ElevationAndTraversabilityAt(map, 1.525, 1.0);
  EXPECT_FLOAT_EQ(face_t, 0.0f) << "the face is an obstacle";
  EXPECT_NEAR(face_elevation, 0.325f, 1e-5) << "at the height of its top";
  EXPECT_FLOAT_EQ(ElevationAndTraversabilityAt(map, 1.825, 1.0).second, 1.0f)
      << "floor 0.3 m beside the face";
  EXPECT_FLOAT_EQ(ElevationAndTraversabilityAt(map, 1.225, 1.0).second, 1.0f)
      << "floor 0.3 m on its other side";
}

TEST(MergedElevationTest, FloorsAndStepsKeepTheMeanOfTheirPoints) {
  // Two sessions put a floor one voxel apart, and a 10 cm step's riser cells hold the floor,
  // the riser and the step's top: none rises more than obstacle_height, so all keep the
  // mean height and the step stays walkable.
  std::vector<Eigen::Vector3f> cloud;
  AddFloor(cloud, 0, 2, 0, 2);
  AddPlate(cloud, 0, 1, 0, 2, 0.05);                // the second session's floor, 5 cm up
  AddBlock(cloud, 2, 2.05, 0, 2, 0.0, 0.1);         // the riser: z 0.025 and 0.075
  AddPlate(cloud, 2, 3, 0, 2, 0.1);                 // the step's top: z 0.125
  const ElevationMap map = BuildMergedElevationMap(cloud, {}, TerrainOptions());
  EXPECT_NEAR(ElevationAndTraversabilityAt(map, 0.5, 1.0).first, 0.05f, 1e-5);
  const auto [riser_elevation, riser_t] = ElevationAndTraversabilityAt(map, 2.025, 1.0);
  EXPECT_NEAR(riser_elevation, 0.075f, 1e-5);
  EXPECT_GT(riser_t, 0.0f) << "a 10 cm step is walkable";
}

TEST(MergedElevationTest, NoClustersUsesTheWholeCloud) {
  const ElevationMap with = BuildMergedElevationMap(Building(), {ClusterOver("all", -1, -1, 11, 6)}, TerrainOptions());
  const ElevationMap without = BuildMergedElevationMap(Building(), {}, TerrainOptions());
  ExpectSameCells(with, without);
}

TEST(MergedElevationTest, RegionUpdateEqualsFullRebuild) {
  TerrainOptions options;
  const std::vector<PlaceCluster> rooms = Rooms();
  ElevationMap map = BuildMergedElevationMap(Building(), rooms, options);
  // The merge: a box appears in room b and the table in room a is moved away.
  std::vector<Eigen::Vector3f> after;
  for (const Eigen::Vector3f& p : Building())
    if (!(p.x() >= 1 && p.x() < 2 && p.y() >= 1 && p.y() < 2 && p.z() > 0.05)) after.push_back(p);
  AddBlock(after, 7, 7.5, 3, 3.5, 0.05, 0.5);
  Eigen::AlignedBox3d changed(Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(2, 2, 1));
  changed.extend(Eigen::AlignedBox3d(Eigen::Vector3d(7, 3, 0), Eigen::Vector3d(7.5, 3.5, 0.5)));
  ElevationBuildReport report;
  UpdateElevationRegion(map, after, changed, rooms, options, &report);
  EXPECT_LT(report.cells_written, map.grid.cell_count());
  ExpectSameCells(map, BuildMergedElevationMap(after, rooms, options));
}

TEST(MergedElevationTest, RegionUpdateGrowsTheGridForNewGround) {
  TerrainOptions options;
  std::vector<PlaceCluster> rooms = Rooms();
  ElevationMap map = BuildMergedElevationMap(Building(), rooms, options);
  const GridGeometry before = map.grid;
  // A new session walks a corridor south of the rooms: new ground and a new cluster.
  std::vector<Eigen::Vector3f> after = Building();
  AddFloor(after, 2, 4, -6, 0);
  rooms.push_back(ClusterOver("corridor", 1.9, -6.1, 4.1, 0.1));
  UpdateElevationRegion(map, after, Eigen::AlignedBox3d(Eigen::Vector3d(1.9, -6.1, -1), Eigen::Vector3d(4.1, 0.1, 3)),
                        rooms, options);
  EXPECT_LT(map.grid.origin.y(), before.origin.y());
  const double shift = (map.grid.origin.y() - before.origin.y()) / 0.05;
  EXPECT_NEAR(shift, std::round(shift), 1e-9) << "the grown grid must stay on the lattice";
  ExpectSameCells(map, BuildMergedElevationMap(after, rooms, options));
}

TEST(MergedElevationTest, EmptyChangeLeavesTheMapAlone) {
  TerrainOptions options;
  ElevationMap map = BuildMergedElevationMap(Building(), Rooms(), options);
  const ElevationMap before = map;
  UpdateElevationRegion(map, {}, Eigen::AlignedBox3d(), Rooms(), options);
  EXPECT_EQ(map.grid, before.grid);
  ExpectSameCells(map, before);
}

}  // namespace
}  // namespace exomap::core::terrain
