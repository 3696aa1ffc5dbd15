#pragma once
// A small synthetic floor as a map snapshot, for the navigation service tests and benchmark.

#include <memory>

#include "core/planning/navigation_grid.h"
#include "core/planning/roadmap.h"
#include "server/map_view.h"

namespace exomap::server::testing {

namespace terrain = core::terrain;
namespace planning = core::planning;

// The floor: 10 x 6 m at 5 cm, ground z = 0.01 x. A wall at x in [4.9, 5.1] with a door at
// y in [2.5, 3.5] splits it into the office (west) and the meeting room (east); a closed
// wall at x in [8.4, 8.6] cuts off the storage room (x > 8.6). Unknown ground for y > 5.5.
constexpr double kWidth = 10.0, kHeight = 6.0;

inline bool IsWall(double x, double y) {
  if (x >= 4.9 && x <= 5.1) return y < 2.5 || y > 3.5;
  return x >= 8.4 && x <= 8.6;
}

inline terrain::ElevationMap MakeFloor() {
  terrain::ElevationMap map;
  map.grid.resolution = 0.05;
  map.grid.width = static_cast<int>(kWidth / 0.05 + 0.5);
  map.grid.height = static_cast<int>(kHeight / 0.05 + 0.5);
  map.elevation.assign(map.grid.cell_count(), terrain::kUnknown);
  map.traversability.assign(map.grid.cell_count(), terrain::kUnknown);
  for (int row = 0; row < map.grid.height; ++row) {
    for (int col = 0; col < map.grid.width; ++col) {
      const Eigen::Vector2d c = map.grid.CenterOf(col, row);
      if (c.y() > 5.5) continue;
      const int64_t i = map.grid.Index(col, row);
      map.elevation[i] = static_cast<float>(0.01 * c.x());
      map.traversability[i] = IsWall(c.x(), c.y()) ? 0.0f : 1.0f;
    }
  }
  return map;
}

inline LabelledPlace Place(const std::string& label, const std::vector<Eigen::Vector2d>& xy) {
  LabelledPlace place;
  place.label = label;
  for (const Eigen::Vector2d& p : xy) {
    place.vertex_positions.emplace_back(p.x(), p.y(), 0.0);
    place.centroid += place.vertex_positions.back() / static_cast<double>(xy.size());
  }
  return place;
}

inline std::vector<LabelledPlace> MakePlaces() {
  return {Place("office", {{1, 1}, {2, 1}, {2, 2}, {1, 4.5}, {3, 3}, {3.5, 3}}),
          Place("corridor", {{4.4, 3}, {5, 3}, {5.6, 3}}),
          Place("meeting_room", {{6.5, 3.5}, {7, 4}, {7.5, 4.5}}),
          Place("storage", {{9.2, 3}, {9.4, 3.2}})};
}

// The floor with its roadmap (OMPL PRM, 1,500 milestones: a few seconds) as `version`. The
// milestone count ends the build, never the clock (roadmap_seconds is far beyond it), so a
// loaded machine gets the same roadmap as a quiet one.
inline core::StatusOr<std::shared_ptr<MapSnapshot>> MakeFloorSnapshot(int64_t version) {
  auto elevation = std::make_shared<terrain::ElevationMap>(MakeFloor());
  planning::PlannerOptions options;
  options.max_milestones = 1500;
  options.roadmap_seconds = 600;
  auto roadmap = planning::Roadmap::Build(
      planning::BuildNavigationGrid(*elevation, nullptr, options), elevation.get(), options);
  if (!roadmap.ok()) return roadmap.status();
  auto snapshot = std::make_shared<MapSnapshot>();
  snapshot->version = version;
  snapshot->elevation = elevation;
  snapshot->roadmap = std::move(roadmap).value();
  snapshot->places = MakePlaces();
  return snapshot;
}

}  // namespace exomap::server::testing
