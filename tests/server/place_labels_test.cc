#include "server/place_labels.h"

#include <gtest/gtest.h>

namespace exomap::server {
namespace {

LabelledPlace Place(const std::string& label, const std::vector<Eigen::Vector2d>& xy) {
  LabelledPlace place;
  place.label = label;
  for (const Eigen::Vector2d& p : xy) {
    place.vertex_positions.emplace_back(p.x(), p.y(), 0.0);
    place.centroid += place.vertex_positions.back() / static_cast<double>(xy.size());
  }
  return place;
}

// Two offices at the ends of a corridor along x.
std::vector<LabelledPlace> Floor() {
  return {Place("office", {{0, 0}, {1, 0}}), Place("corridor", {{3, 0}, {5, 0}, {7, 0}}),
          Place("office", {{9, 0}, {10, 0}}), Place("", {{5, 5}})};
}

TEST(PlaceLabelsTest, GoalLabelPicksThePlaceNearestTheStart) {
  const auto places = Floor();
  const LabelledPlace* near_east = NearestPlaceWithLabel(places, "office", {8, 0});
  ASSERT_NE(near_east, nullptr);
  EXPECT_NEAR(near_east->centroid.x(), 9.5, 1e-9);
  const LabelledPlace* near_west = NearestPlaceWithLabel(places, "office", {2, 0});
  ASSERT_NE(near_west, nullptr);
  EXPECT_NEAR(near_west->centroid.x(), 0.5, 1e-9);
  EXPECT_EQ(NearestPlaceWithLabel(places, "kitchen", {0, 0}), nullptr);
  EXPECT_EQ(KnownLabels(places), (std::vector<std::string>{"corridor", "office"}));
}

TEST(PlaceLabelsTest, PathThroughTheCorridorNamesEachPlaceOnceInOrder) {
  const auto places = Floor();
  // A two-waypoint path: only sampling along it sees the corridor in between.
  EXPECT_EQ(PlacesAlongPath(places, {{0, 0}, {10, 0}}),
            (std::vector<std::string>{"office", "corridor", "office"}));
  // Far from every vertex (y = 3 m): no label.
  EXPECT_TRUE(PlacesAlongPath(places, {{0, 3}, {10, 3}}).empty());
  // Unlabelled vertices never name a place.
  EXPECT_TRUE(PlacesAlongPath(places, {{5, 5}, {5.1, 5}}).empty());
}

}  // namespace
}  // namespace exomap::server
