#include "core/planning/roadmap.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "core/planning/grid_astar.h"
#include "tests/core/planning/planning_test_util.h"

namespace exomap::core::planning {
namespace {

using Clock = std::chrono::steady_clock;
using testing::Door;
using testing::MakeFloor;
using testing::MakeWalledRoom;

// The milestone count ends the build, never the clock (roadmap_seconds is far beyond it), so
// a loaded machine builds the same roadmap as a quiet one.
PlannerOptions SmallOptions() {
  PlannerOptions options;
  options.max_milestones = 1500;
  options.roadmap_seconds = 600;
  return options;
}

std::unique_ptr<Roadmap> BuildOrDie(NavigationGrid nav, const PlannerOptions& options = SmallOptions()) {
  auto roadmap = Roadmap::Build(std::move(nav), nullptr, options);
  EXPECT_TRUE(roadmap.ok()) << roadmap.status().ToString();
  return roadmap.ok() ? std::move(roadmap).value() : nullptr;
}

// A deadline no query here comes near: a passed deadline cuts the search and skips the
// shortcut, which on a starved machine would change the path these tests check. Deadlines
// are tested on their own (PassedDeadlineIsReported); how fast queries are is measured by
// tests/bench/planning_bench, not asserted here.
Clock::time_point FarDeadline() { return Clock::now() + std::chrono::minutes(10); }

// True when every motion between consecutive waypoints is valid on the roadmap's grid.
bool PathIsWalkable(const Roadmap& roadmap, const PlannedPath& path) {
  const FootprintChecker checker(roadmap.grid(), roadmap.options());
  for (size_t i = 1; i < path.waypoints.size(); ++i) {
    const Waypoint& a = path.waypoints[i - 1];
    const Waypoint& b = path.waypoints[i];
    if (!checker.IsMotionValid({a.x, a.y}, {b.x, b.y})) return false;
  }
  return true;
}

// The y where the path crosses x = 5 (the wall), or NaN.
double CrossingY(const PlannedPath& path) {
  for (size_t i = 1; i < path.waypoints.size(); ++i) {
    const Waypoint& a = path.waypoints[i - 1];
    const Waypoint& b = path.waypoints[i];
    if ((a.x - 5) * (b.x - 5) <= 0 && a.x != b.x) return a.y + (b.y - a.y) * (5 - a.x) / (b.x - a.x);
  }
  return std::nan("");
}

TEST(RoadmapTest, PathGoesThroughTheDoorAndIsNearTheGridOptimum) {
  auto roadmap = BuildOrDie(MakeWalledRoom({{4.0, 0.8}}));
  ASSERT_NE(roadmap, nullptr);
  const Eigen::Vector2d start(1.0, 1.0), goal(9.0, 1.0);
  const PlannedPath path = roadmap->Plan(start, goal, FarDeadline());
  ASSERT_EQ(path.status, PlanStatus::kOk) << path.message;
  EXPECT_TRUE(PathIsWalkable(*roadmap, path));
  const double y = CrossingY(path);
  EXPECT_GT(y, 4.2);
  EXPECT_LT(y, 4.6);
  EXPECT_NEAR(path.waypoints.front().x, start.x(), 1e-9);
  EXPECT_NEAR(path.waypoints.back().y, goal.y(), 1e-9);
  const GridAStarResult optimum = GridAStar(roadmap->grid(), roadmap->options()).Plan(start, goal);
  ASSERT_TRUE(optimum.found);
  EXPECT_LT(path.length, 1.05 * optimum.length);
}

TEST(RoadmapTest, WaypointsFaceTheDirectionOfTravel) {
  auto roadmap = BuildOrDie(MakeWalledRoom({{4.0, 0.8}}));
  const PlannedPath path = roadmap->Plan({1.0, 1.0}, {9.0, 1.0}, FarDeadline());
  ASSERT_EQ(path.status, PlanStatus::kOk);
  ASSERT_GE(path.waypoints.size(), 3u);
  const Waypoint& a = path.waypoints[0];
  const Waypoint& b = path.waypoints[1];
  EXPECT_NEAR(a.yaw, std::atan2(b.y - a.y, b.x - a.x), 1e-9);
}

// "At once": from the components of the milestones in reach, without searching the graph
// (no node expanded). The latency of such answers is planning_bench's unreachable_* figures.
TEST(RoadmapTest, UnreachableGoalIsAnsweredAtOnce) {
  auto roadmap = BuildOrDie(MakeWalledRoom({}));  // no door
  ASSERT_NE(roadmap, nullptr);
  const PlannedPath path = roadmap->Plan({1.0, 1.0}, {9.0, 1.0}, FarDeadline());
  EXPECT_EQ(path.status, PlanStatus::kDisconnected);
  EXPECT_EQ(path.expanded, 0) << "answered by a graph search, not from the components";
  EXPECT_FALSE(path.message.empty());
  EXPECT_GE(roadmap->stats().components, 2);
}

TEST(RoadmapTest, StartOrGoalWhereTheBodyDoesNotFit) {
  auto roadmap = BuildOrDie(MakeWalledRoom({{4.0, 0.8}}));
  EXPECT_EQ(roadmap->Plan({5.0, 1.0}, {9.0, 1.0}, FarDeadline()).status,
            PlanStatus::kStartNotTraversable);  // inside the wall
  EXPECT_EQ(roadmap->Plan({1.0, 1.0}, {5.15, 1.0}, FarDeadline()).status,
            PlanStatus::kGoalNotTraversable);  // beside the wall, closer than half the body
  EXPECT_EQ(roadmap->Plan({1.0, 1.0}, {20.0, 1.0}, FarDeadline()).status,
            PlanStatus::kGoalNotTraversable);  // off the map
  const auto nearest = roadmap->NearestValid({5.15, 1.0}, 1.0);
  ASSERT_TRUE(nearest.has_value());
  EXPECT_GT(nearest->x(), 5.3);
  EXPECT_LT(nearest->x(), 5.45);
  EXPECT_FALSE(roadmap->NearestValid({5.0, 1.0}, 0.1).has_value());
}

TEST(RoadmapTest, PassedDeadlineIsReported) {
  auto roadmap = BuildOrDie(MakeWalledRoom({{4.0, 0.8}}));
  const PlannedPath path = roadmap->Plan({1.0, 1.0}, {9.0, 1.0}, Clock::now() - std::chrono::seconds(1));
  EXPECT_EQ(path.status, PlanStatus::kDeadlineExceeded);
  EXPECT_TRUE(path.waypoints.empty());
}

TEST(RoadmapTest, QueriesDoNotGrowTheRoadmap) {
  auto roadmap = BuildOrDie(MakeWalledRoom({{4.0, 0.8}}));
  const RoadmapStats before = roadmap->stats();
  const std::string bytes = roadmap->Serialize();
  for (int i = 0; i < 50; ++i) {
    roadmap->Plan({1.0 + 0.05 * i, 1.0}, {9.0, 5.0 - 0.05 * i}, FarDeadline());
  }
  EXPECT_EQ(roadmap->stats().milestones, before.milestones);
  EXPECT_EQ(roadmap->stats().edges, before.edges);
  EXPECT_EQ(roadmap->Serialize(), bytes);
}

TEST(RoadmapTest, RepairReroutesAroundANewObstacleAndBackWhenItGoes) {
  const std::vector<Door> both_open = {{1.0, 0.8}, {4.5, 0.8}};
  const std::vector<Door> near_closed = {{1.0, 0.8, false}, {4.5, 0.8}};
  auto roadmap = BuildOrDie(MakeWalledRoom(both_open));
  const Eigen::Vector2d start(2.0, 1.4), goal(8.0, 1.4);
  const std::vector<Region> door = {{{4.8, 0.9}, {5.2, 1.9}}};

  const PlannedPath short_route = roadmap->Plan(start, goal, FarDeadline());
  ASSERT_EQ(short_route.status, PlanStatus::kOk);
  EXPECT_LT(CrossingY(short_route), 2.0);

  auto blocked = roadmap->Repaired(MakeWalledRoom(near_closed), nullptr, door);
  ASSERT_TRUE(blocked.ok()) << blocked.status().ToString();
  EXPECT_GT((*blocked)->stats().kept_milestones, roadmap->stats().milestones * 8 / 10);
  const PlannedPath detour = (*blocked)->Plan(start, goal, FarDeadline());
  ASSERT_EQ(detour.status, PlanStatus::kOk);
  EXPECT_TRUE(PathIsWalkable(**blocked, detour));
  EXPECT_GT(CrossingY(detour), 4.5);
  const GridAStarResult detour_optimum =
      GridAStar((*blocked)->grid(), (*blocked)->options()).Plan(start, goal);
  EXPECT_LT(detour.length, 1.05 * detour_optimum.length);

  auto reopened = (*blocked)->Repaired(MakeWalledRoom(both_open), nullptr, door);
  ASSERT_TRUE(reopened.ok());
  const PlannedPath back = (*reopened)->Plan(start, goal, FarDeadline());
  ASSERT_EQ(back.status, PlanStatus::kOk);
  EXPECT_LT(CrossingY(back), 2.0);
  EXPECT_LT(back.length, 1.05 * short_route.length);
}

TEST(RoadmapTest, SerialisationRoundTripAnswersTheSame) {
  auto roadmap = BuildOrDie(MakeWalledRoom({{4.0, 0.8}}));
  const std::string bytes = roadmap->Serialize();
  auto loaded = Roadmap::Deserialize(bytes, MakeWalledRoom({{4.0, 0.8}}), nullptr, SmallOptions());
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  EXPECT_EQ((*loaded)->stats().milestones, roadmap->stats().milestones);
  EXPECT_EQ((*loaded)->stats().components, roadmap->stats().components);
  EXPECT_EQ((*loaded)->Serialize(), bytes);
  const PlannedPath a = roadmap->Plan({1.0, 1.0}, {9.0, 1.0}, FarDeadline());
  const PlannedPath b = (*loaded)->Plan({1.0, 1.0}, {9.0, 1.0}, FarDeadline());
  EXPECT_DOUBLE_EQ(a.length, b.length);

  EXPECT_EQ(Roadmap::Deserialize(bytes.substr(0, bytes.size() - 3), MakeWalledRoom({{4.0, 0.8}}),
                                 nullptr, SmallOptions()).status().code(),
            StatusCode::kDataLoss);
  EXPECT_EQ(Roadmap::Deserialize(bytes, MakeFloor(4, 4, [](double, double) { return true; }),
                                 nullptr, SmallOptions()).status().code(),
            StatusCode::kInvalidArgument);
}

// The format-1 bytes earlier releases stored: "EXRM", format 1, then the same body that
// format 2 puts behind its 20-byte blob header (size and CRC-32), with no size and no CRC.
std::string FormatOneBytes(const std::string& format_two) {
  const uint32_t one = 1;
  return "EXRM" + std::string(reinterpret_cast<const char*>(&one), 4) + format_two.substr(20);
}

TEST(RoadmapTest, RoadmapStoredByAnEarlierReleaseLoadsAndAnswersTheSame) {
  auto roadmap = BuildOrDie(MakeWalledRoom({{4.0, 0.8}}));
  const std::string bytes = roadmap->Serialize();
  ASSERT_EQ(bytes.substr(0, 8), std::string("EXRM\x02\0\0\0", 8));
  auto old = Roadmap::Deserialize(FormatOneBytes(bytes), MakeWalledRoom({{4.0, 0.8}}), nullptr,
                                  SmallOptions());
  ASSERT_TRUE(old.ok()) << old.status().ToString();
  EXPECT_EQ((*old)->Serialize(), bytes);  // saved again, it is format 2
  const PlannedPath a = roadmap->Plan({1.0, 1.0}, {9.0, 1.0}, FarDeadline());
  const PlannedPath b = (*old)->Plan({1.0, 1.0}, {9.0, 1.0}, FarDeadline());
  EXPECT_DOUBLE_EQ(a.length, b.length);
}

TEST(RoadmapTest, AFlippedByteInAStoredRoadmapIsDataLoss) {
  auto roadmap = BuildOrDie(MakeWalledRoom({{4.0, 0.8}}));
  std::string bytes = roadmap->Serialize();
  bytes[bytes.size() / 2] ^= 0x10;  // a milestone coordinate: still parses, but the CRC differs
  auto loaded = Roadmap::Deserialize(bytes, MakeWalledRoom({{4.0, 0.8}}), nullptr, SmallOptions());
  EXPECT_EQ(loaded.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(loaded.status().message().find("roadmap: CRC mismatch"), std::string::npos)
      << loaded.status().message();
}

TEST(RoadmapTest, AMapWithNoRoomForTheBodyIsRefused) {
  auto roadmap = Roadmap::Build(MakeFloor(3, 3, [](double, double y) { return std::abs(y - 1.5) < 0.2; }),
                                nullptr, SmallOptions());
  EXPECT_EQ(roadmap.status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace exomap::core::planning
