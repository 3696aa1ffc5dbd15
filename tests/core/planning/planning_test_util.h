#pragma once
// Small hand-made floors for the planning tests.

#include <functional>

#include "core/planning/navigation_grid.h"

namespace exomap::core::planning::testing {

// A width x height metre floor at 5 cm from (0, 0), free where is_free(x, y) at cell centres.
inline NavigationGrid MakeFloor(double width, double height,
                                const std::function<bool(double, double)>& is_free) {
  terrain::GridGeometry g;
  g.resolution = 0.05;
  g.width = static_cast<int>(width / g.resolution + 0.5);
  g.height = static_cast<int>(height / g.resolution + 0.5);
  std::vector<uint8_t> free(g.cell_count(), 0);
  for (int row = 0; row < g.height; ++row) {
    for (int col = 0; col < g.width; ++col) {
      const Eigen::Vector2d c = g.CenterOf(col, row);
      free[g.Index(col, row)] = is_free(c.x(), c.y());
    }
  }
  return MakeNavigationGrid(g, std::move(free));
}

// A 10 x 6 m room split by a wall (x in [4.9, 5.1]) with doors: each door spans
// [y0, y0 + width] in y. `open` closes a door when false.
struct Door {
  double y0, width;
  bool open = true;
};

inline NavigationGrid MakeWalledRoom(const std::vector<Door>& doors) {
  return MakeFloor(10.0, 6.0, [doors](double x, double y) {
    if (x < 4.9 || x > 5.1) return true;
    for (const Door& d : doors) {
      if (d.open && y >= d.y0 && y <= d.y0 + d.width) return true;
    }
    return false;
  });
}

}  // namespace exomap::core::planning::testing
