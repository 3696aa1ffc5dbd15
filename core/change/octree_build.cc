// Session octrees from placed scans, serialisation and voxel export.

#include <octomap/OcTree.h>

#include <cmath>
#include <sstream>

#include "core/change/change_detection.h"
#include "core/change/octree_voxels.h"

namespace exomap::core::change {

bool OctreeOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* message) {
    if (why) *why = message;
    return false;
  };
  if (!(resolution > 0)) return fail("resolution must be positive");
  if (!(max_range > 0)) return fail("max_range must be positive");
  if (!(prob_hit > 0.5 && prob_hit < 1)) return fail("prob_hit must be in (0.5, 1)");
  if (!(prob_miss > 0 && prob_miss < 0.5)) return fail("prob_miss must be in (0, 0.5)");
  if (!(clamping_min > 0 && clamping_min < 0.5 && clamping_max > 0.5 && clamping_max < 1))
    return fail("clamping thresholds must be in (0, 0.5) and (0.5, 1)");
  return true;
}

PlacedScan PlaceKeyframeScan(const Pose& T_map_base, const Pose& T_base_camera,
                             const std::vector<Eigen::Vector3f>& cloud_in_base) {
  const Eigen::Isometry3d map_base = T_map_base.ToIsometry();
  const Eigen::Isometry3f map_base_f = map_base.cast<float>();
  PlacedScan scan;
  scan.origin = (map_base * T_base_camera.ToIsometry()).translation();
  scan.points.reserve(cloud_in_base.size());
  for (const auto& p : cloud_in_base) {
    if (p.allFinite()) scan.points.push_back(map_base_f * p);
  }
  return scan;
}

StatusOr<std::unique_ptr<octomap::OcTree>> BuildSessionOctree(const std::vector<PlacedScan>& scans,
                                                              const OctreeOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return InvalidArgument("octree options: " + why);
  auto tree = std::make_unique<octomap::OcTree>(options.resolution);
  tree->setProbHit(options.prob_hit);
  tree->setProbMiss(options.prob_miss);
  tree->setClampingThresMin(options.clamping_min);
  tree->setClampingThresMax(options.clamping_max);
  for (const auto& scan : scans) {
    if (!scan.origin.allFinite()) return InvalidArgument("a scan origin is not finite");
    octomap::Pointcloud cloud;
    cloud.reserve(scan.points.size());
    for (const auto& p : scan.points) cloud.push_back(p.x(), p.y(), p.z());
    const octomap::point3d origin(scan.origin.x(), scan.origin.y(), scan.origin.z());
    tree->insertPointCloud(cloud, origin, options.max_range, /*lazy_eval=*/true,
                           /*discretize=*/true);
  }
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

std::string SerializeOctree(const octomap::OcTree& tree) {
  std::ostringstream out;
  tree.write(out);
  return out.str();
}

StatusOr<std::unique_ptr<octomap::OcTree>> DeserializeOctree(std::string_view bytes) {
  std::istringstream in{std::string(bytes)};
  std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(in));
  if (!abstract) return InvalidArgument("octree bytes are not an OctoMap .ot stream");
  auto* tree = dynamic_cast<octomap::OcTree*>(abstract.get());
  if (!tree)
    return InvalidArgument("octree bytes hold a " + abstract->getTreeType() +
                           ", expected an OcTree");
  abstract.release();
  return std::unique_ptr<octomap::OcTree>(tree);
}

std::string ExportBinaryOctree(const octomap::OcTree& tree) {
  std::ostringstream out;
  tree.writeBinaryConst(out);
  return out.str();
}

std::vector<Eigen::Vector3f> OccupiedVoxelCenters(const octomap::OcTree& tree) {
  std::vector<Eigen::Vector3f> centers;
  ForEachOccupiedVoxel(tree, [&](const octomap::OcTreeKey& key) {
    const octomap::point3d c = tree.keyToCoord(key);
    centers.emplace_back(c.x(), c.y(), c.z());
  });
  return centers;
}

}  // namespace exomap::core::change
