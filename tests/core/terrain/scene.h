#pragma once
// Synthetic indoor geometry as occupied 5 cm voxel centres, the form the lifelong map's
// points take: floors, steps, table tops, walls, ceilings.

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace exomap::core::terrain::testing {

constexpr double kVoxel = 0.05;

// Centre of the voxel holding coordinate v.
inline float VoxelCentre(double v) { return static_cast<float>((std::floor(v / kVoxel + 1e-9) + 0.5) * kVoxel); }

// A horizontal one-voxel-thick plate over [x0, x1) x [y0, y1) whose voxels hold height z.
inline void AddPlate(std::vector<Eigen::Vector3f>& cloud, double x0, double x1, double y0, double y1,
                     double z) {
  for (double x = x0 + kVoxel / 2; x < x1; x += kVoxel)
    for (double y = y0 + kVoxel / 2; y < y1; y += kVoxel)
      cloud.emplace_back(VoxelCentre(x), VoxelCentre(y), VoxelCentre(z));
}

// A solid block of voxels over [x0, x1) x [y0, y1) x [z0, z1) (walls, legs, jambs).
inline void AddBlock(std::vector<Eigen::Vector3f>& cloud, double x0, double x1, double y0, double y1,
                     double z0, double z1) {
  for (double z = z0 + kVoxel / 2; z < z1; z += kVoxel) AddPlate(cloud, x0, x1, y0, y1, z);
}

// A floor at height 0 over [x0, x1) x [y0, y1) (its voxels' centres sit at z = 0.025).
inline void AddFloor(std::vector<Eigen::Vector3f>& cloud, double x0, double x1, double y0, double y1) {
  AddPlate(cloud, x0, x1, y0, y1, 0.0);
}

}  // namespace exomap::core::terrain::testing
