#pragma once
// The roadmap as compact arrays: milestones, undirected edges in CSR form, connected
// components, and a bucket index for nearest-milestone look-ups. Immutable once built.

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

namespace exomap::core::planning {

struct Milestone {
  double x = 0, y = 0, yaw = 0;
};

struct RoadmapGraph {
  std::vector<Milestone> milestones;
  std::vector<int64_t> offsets;     // milestones.size() + 1 entries into neighbors
  std::vector<int32_t> neighbors;   // both directions of every edge
  std::vector<float> lengths;       // metres, parallel to neighbors
  std::vector<int32_t> component;   // per milestone; equal ids = connected
  int32_t component_count = 0;

  // Bucket index: square buckets of bucket_size metres from bucket_origin.
  Eigen::Vector2d bucket_origin = Eigen::Vector2d::Zero();
  double bucket_size = 1.0;
  int bucket_cols = 0, bucket_rows = 0;
  std::vector<int64_t> bucket_offsets;  // bucket_cols * bucket_rows + 1
  std::vector<int32_t> bucket_items;    // milestone ids per bucket

  // ALT landmarks: graph distances from landmark_count milestones spread by farthest-point
  // selection, landmark_distance[l * milestones.size() + v] (infinity when unreachable).
  int landmark_count = 0;
  std::vector<float> landmark_distance;

  int64_t edge_count() const { return static_cast<int64_t>(neighbors.size()) / 2; }
  Eigen::Vector2d Position(int32_t id) const { return {milestones[id].x, milestones[id].y}; }

  // Up to k milestones within radius of p, nearest first.
  std::vector<int32_t> Nearest(const Eigen::Vector2d& p, int k, double radius) const;
};

// Builds CSR adjacency, components and the bucket index from milestones and undirected
// edges (pairs of milestone ids; duplicates and self-loops are dropped).
RoadmapGraph MakeRoadmapGraph(std::vector<Milestone> milestones,
                              std::vector<std::pair<int32_t, int32_t>> edges,
                              const Eigen::Vector2d& area_min, const Eigen::Vector2d& area_max,
                              double bucket_size);

// All undirected edges (u < v) of the graph.
std::vector<std::pair<int32_t, int32_t>> EdgeList(const RoadmapGraph& graph);

}  // namespace exomap::core::planning
