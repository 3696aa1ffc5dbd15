#include "core/change/body_carving.h"

#include <algorithm>
#include <cmath>

namespace exomap::core::change {
namespace {

// Adds the keys of the carving box centred at `base` to `keys`.
void AddBoxKeys(const octomap::OcTree& tree, const Eigen::Vector3d& base, const BodyCarving& c,
                octomap::KeySet& keys) {
  const double step = tree.getResolution();
  for (double x = base.x() - c.half_width; x <= base.x() + c.half_width + 1e-9; x += step) {
    for (double y = base.y() - c.half_width; y <= base.y() + c.half_width + 1e-9; y += step) {
      for (double z = base.z() - c.below; z <= base.z() + c.above + 1e-9; z += step) {
        octomap::OcTreeKey key;
        if (tree.coordToKeyChecked(x, y, z, key)) keys.insert(key);
      }
    }
  }
}

}  // namespace

size_t CarveWalkedVolume(octomap::OcTree& tree, const std::vector<Eigen::Vector3d>& trajectory,
                         const BodyCarving& carving) {
  if (carving.half_width <= 0 || trajectory.empty()) return 0;
  octomap::KeySet keys;
  const double spacing = 0.5 * tree.getResolution();
  for (size_t k = 0; k < trajectory.size(); ++k) {
    const Eigen::Vector3d& a = trajectory[k];
    const Eigen::Vector3d& b = trajectory[std::min(k + 1, trajectory.size() - 1)];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
    for (int s = 0; s <= steps; ++s) AddBoxKeys(tree, a + (b - a) * (double(s) / steps), carving, keys);
  }
  const float free_value = tree.getClampingThresMinLog();
  for (const octomap::OcTreeKey& key : keys) tree.setNodeValue(key, free_value, /*lazy_eval=*/true);
  tree.updateInnerOccupancy();
  tree.prune();
  return keys.size();
}

}  // namespace exomap::core::change
