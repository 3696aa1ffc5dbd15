#include "core/terrain/place_clusters.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/common/union_find.h"

namespace exomap::core::terrain {
namespace {

struct CellKey {
  int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};
struct CellKeyHash {
  size_t operator()(const CellKey& k) const {
    return static_cast<size_t>(k.x * 73856093LL ^ k.y * 19349663LL ^ k.z * 83492791LL);
  }
};

// Joins every pair of vertices (of one label) closer than `link` using a hash grid of
// cell size `link`, so the cost is near linear in the vertex count.
void LinkNearby(const std::vector<Eigen::Vector3d>& positions, const std::vector<size_t>& ids,
                double link, UnionFind& sets) {
  if (link <= 0) return;
  std::unordered_map<CellKey, std::vector<size_t>, CellKeyHash> grid;
  auto key_of = [link](const Eigen::Vector3d& p) {
    return CellKey{static_cast<int64_t>(std::floor(p.x() / link)),
                   static_cast<int64_t>(std::floor(p.y() / link)),
                   static_cast<int64_t>(std::floor(p.z() / link))};
  };
  for (size_t id : ids) grid[key_of(positions[id])].push_back(id);
  const double link2 = link * link;
  for (size_t id : ids) {
    const CellKey k = key_of(positions[id]);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = grid.find({k.x + dx, k.y + dy, k.z + dz});
          if (it == grid.end()) continue;
          for (size_t other : it->second) {
            if (other > id && (positions[other] - positions[id]).squaredNorm() < link2)
              sets.Unite(static_cast<int32_t>(id), static_cast<int32_t>(other));
          }
        }
  }
}

}  // namespace

std::vector<PlaceCluster> ClusterVerticesByLabel(
    const core::MapState& state, const std::map<core::MapVertexKey, std::string>& labels,
    const TerrainOptions& options,
    const std::map<core::MapVertexKey, Eigen::AlignedBox3d>& submap_bounds) {
  std::vector<core::MapVertexKey> keys;
  std::vector<Eigen::Vector3d> positions;
  std::map<std::string, std::vector<size_t>> by_label;
  for (const auto& [key, pose] : state.poses) {
    auto it = labels.find(key);
    by_label[it == labels.end() ? std::string() : it->second].push_back(keys.size());
    keys.push_back(key);
    positions.push_back(pose.translation);
  }
  UnionFind sets(keys.size());
  for (const auto& [label, ids] : by_label) {
    LinkNearby(positions, ids, options.cluster_link_distance, sets);
  }
  // Vertices are visited in key order, so each root is the cluster's first vertex.
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(options.crop_margin);
  std::map<int32_t, PlaceCluster> by_root;
  for (const auto& [label, ids] : by_label) {
    for (size_t id : ids) {
      PlaceCluster& cluster = by_root[sets.Find(static_cast<int32_t>(id))];
      cluster.label = label;
      cluster.vertices.push_back(keys[id]);
      cluster.centroid += positions[id];
      auto box = submap_bounds.find(keys[id]);
      if (box != submap_bounds.end() && !box->second.isEmpty()) {
        cluster.bounds.extend(box->second);
      } else {
        cluster.bounds.extend(positions[id] - margin);
        cluster.bounds.extend(positions[id] + margin);
      }
    }
  }
  std::vector<PlaceCluster> clusters;
  for (auto& [root, cluster] : by_root) {
    cluster.centroid /= static_cast<double>(cluster.vertices.size());
    std::sort(cluster.vertices.begin(), cluster.vertices.end());
    clusters.push_back(std::move(cluster));
  }
  std::sort(clusters.begin(), clusters.end(), [](const PlaceCluster& a, const PlaceCluster& b) {
    return std::tie(a.label, a.vertices.front()) < std::tie(b.label, b.vertices.front());
  });
  return clusters;
}

std::vector<Eigen::Vector3f> CropToBox(const std::vector<Eigen::Vector3f>& points,
                                       const Eigen::AlignedBox3d& box) {
  std::vector<Eigen::Vector3f> inside;
  if (box.isEmpty()) return inside;
  for (const Eigen::Vector3f& p : points) {
    if (box.contains(p.cast<double>())) inside.push_back(p);
  }
  return inside;
}

std::vector<Eigen::Vector3f> CropToCluster(const std::vector<Eigen::Vector3f>& points,
                                           const PlaceCluster& cluster) {
  return CropToBox(points, cluster.bounds);
}

}  // namespace exomap::core::terrain
