#include "sim/world.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "sim/changes.h"
#include "tests/sim/sim_test_world.h"
#include "tests/temp_dir.h"

namespace exomap::sim {
namespace {

TEST(WorldYaml, RoundTripKeepsEveryField) {
  const World w = testing::TestWorld();
  ASSERT_EQ(w.rooms.size(), 2u);
  ASSERT_EQ(w.walls.size(), 5u);
  EXPECT_EQ(w.walls[4].openings.size(), 1u);
  EXPECT_EQ(w.objects[0].kind, "table");
  auto again = ParseWorldYaml(WorldToYaml(w), "round trip");
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ(WorldToYaml(*again), WorldToYaml(w));
  EXPECT_EQ(again->objects[1].size, w.objects[1].size);
  EXPECT_EQ(again->walls[4].openings[0].end, 2.5);
}

TEST(WorldYaml, WriteThenLoadFromFile) {
  const exomap::testing::TempDir tmp;
  const auto path = tmp.path() / "world.yaml";
  ASSERT_TRUE(WriteWorldYaml(testing::TestWorld(), path).ok());
  auto w = LoadWorldYaml(path);
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  EXPECT_EQ(w->name, "test");
  EXPECT_EQ(w->base_dir, path.parent_path());
}

TEST(WorldYaml, ErrorsNameTheProblem) {
  auto missing = LoadWorldYaml("/nonexistent/world.yaml");
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("/nonexistent/world.yaml"), std::string::npos);
  auto bad_tex = ParseWorldYaml(
      "rooms: [{name: a, floor: [[0,0],[1,0],[1,1]], floor_texture: nope}]", "w.yaml");
  ASSERT_FALSE(bad_tex.ok());
  EXPECT_NE(bad_tex.status().message().find("nope"), std::string::npos);
  auto bad_door = ParseWorldYaml(
      "walls: [{from: [0,0], to: [1,0], openings: [{start: 0.5, end: 2}]}]", "w.yaml");
  ASSERT_FALSE(bad_door.ok());
  EXPECT_NE(bad_door.status().message().find("opening"), std::string::npos);
  auto not_yaml = ParseWorldYaml("rooms: [unclosed", "w.yaml");
  EXPECT_FALSE(not_yaml.ok());
}

TEST(WorldLabels, RoomAtGivesTheRoomsLabel) {
  const World w = testing::TestWorld();
  ASSERT_NE(RoomAt(w, {1, 1}), nullptr);
  EXPECT_EQ(RoomAt(w, {1, 1})->label, "lab");
  EXPECT_EQ(RoomAt(w, {7.5, 3})->label, "storage");
  EXPECT_EQ(RoomAt(w, {20, 3}), nullptr);
}

TEST(Changes, AddRemoveMoveAndErrors) {
  const World w = testing::TestWorld();
  Change add;
  add.op = "add";
  add.object.name = "bin";
  add.object.kind = "cylinder";
  add.object.size = {0.3, 0.3, 0.5};
  Change move;
  move.op = "move";
  move.name = "crate";
  move.position = Eigen::Vector3d(2, 1, 0);
  Change remove;
  remove.op = "remove";
  remove.name = "table";
  auto changed = ApplyChanges(w, {add, move, remove});
  ASSERT_TRUE(changed.ok()) << changed.status().ToString();
  ASSERT_EQ(changed->objects.size(), 2u);
  EXPECT_EQ(changed->objects[0].name, "crate");
  EXPECT_EQ(changed->objects[0].position.x(), 2);
  Change unknown;
  unknown.op = "remove";
  unknown.name = "ghost";
  auto bad = ApplyChanges(w, {unknown});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("ghost"), std::string::npos);
}

TEST(Changes, ChangedSurfacesLabelAMovedBox) {
  const World before = testing::TestWorld();
  Change move;
  move.op = "move";
  move.name = "crate";
  move.position = Eigen::Vector3d(1.5, 1.0, 0);
  const World after = *ApplyChanges(before, {move});
  const Eigen::AlignedBox3f all(Eigen::Vector3f(-10, -10, -10), Eigen::Vector3f(10, 10, 10));
  const ChangeCloud c = ChangedSurfaces(before, after, 0.02, all);
  ASSERT_EQ(c.points.size(), c.labels.size());
  int added = 0, removed = 0;
  for (size_t i = 0; i < c.points.size(); ++i) {
    const float x = c.points[i].x();
    if (c.labels[i] == kChangeAdded) {
      ++added;
      EXPECT_NEAR(x, 1.5, 0.26);  // on the box at its new place
    } else {
      ASSERT_EQ(c.labels[i], kChangeRemoved);
      ++removed;
      EXPECT_NEAR(x, 4.5, 0.26);  // on the box at its old place
    }
  }
  EXPECT_GT(added, 1000);
  EXPECT_EQ(added, removed);
  EXPECT_TRUE(ChangedSurfaces(before, before, 0.02, all).points.empty());
}

TEST(Changes, AMoveOntoItsOwnFootprintLeavesTheSharedSurfacesOut) {
  // Shifted by a quarter of its width, the crate keeps three quarters of its top where it
  // was: those points changed neither way, only the uncovered strips and the side walls did.
  const World before = testing::TestWorld();
  const Object* crate = nullptr;
  for (const auto& o : before.objects) {
    if (o.name == "crate") crate = &o;
  }
  ASSERT_NE(crate, nullptr);
  Change move;
  move.op = "move";
  move.name = "crate";
  move.position = crate->position + Eigen::Vector3d(crate->size.x() / 4, 0, 0);
  const World after = *ApplyChanges(before, {move});
  const Eigen::AlignedBox3f all(Eigen::Vector3f(-10, -10, -10), Eigen::Vector3f(10, 10, 10));
  const ChangeCloud c = ChangedSurfaces(before, after, 0.02, all);
  const float top = static_cast<float>(crate->position.z() + crate->size.z());
  const double lo = crate->position.x() - crate->size.x() / 4,
               hi = crate->position.x() + crate->size.x() / 4;
  int top_points = 0, shared_top = 0;
  for (const auto& p : c.points) {
    if (std::abs(p.z() - top) > 1e-3) continue;
    ++top_points;
    if (p.x() > lo + 0.03 && p.x() < hi - 0.03) ++shared_top;
  }
  EXPECT_GT(top_points, 100);
  EXPECT_EQ(shared_top, 0) << "the top both crates share is not a change";
}

}  // namespace
}  // namespace exomap::sim
