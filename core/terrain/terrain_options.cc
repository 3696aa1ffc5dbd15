#include "core/terrain/terrain_options.h"

#include <cmath>

namespace exomap::core::terrain {

std::string TerrainOptions::Validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(cell)) return "cell must be a positive number of metres";
  if (!positive(stride)) return "stride must be a positive number of metres";
  if (!positive(max_step)) return "max_step must be a positive number of metres";
  if (!(obstacle_height > max_step)) return "obstacle_height must exceed max_step";
  if (!positive(height_gap)) return "height_gap must be a positive number of metres";
  if (!(std::isfinite(cluster_link_distance) && cluster_link_distance >= 0))
    return "cluster_link_distance must be >= 0";
  if (!(std::isfinite(crop_margin) && crop_margin >= 0)) return "crop_margin must be >= 0";
  for (double r : overhang_resolutions) {
    if (!positive(r)) return "every overhang resolution must be a positive number of metres";
  }
  if (stride / cell > 200) return "stride / cell exceeds 200 cells";
  return "";
}

}  // namespace exomap::core::terrain
