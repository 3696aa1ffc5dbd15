#include "core/planning/roadmap_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>

#include "core/common/union_find.h"

namespace exomap::core::planning {
namespace {

// Dense component ids 0..count-1, numbered in the order of each component's first milestone.
std::vector<int32_t> ConnectedComponents(size_t n, const std::vector<std::pair<int32_t, int32_t>>& edges,
                                         int32_t* count) {
  UnionFind sets(n);
  for (const auto& [u, v] : edges) sets.Unite(u, v);
  *count = sets.SetCount();
  return sets.SetIds();
}

void BuildAdjacency(RoadmapGraph& graph, const std::vector<std::pair<int32_t, int32_t>>& edges) {
  const size_t n = graph.milestones.size();
  graph.offsets.assign(n + 1, 0);
  for (const auto& [u, v] : edges) {
    ++graph.offsets[u + 1];
    ++graph.offsets[v + 1];
  }
  std::partial_sum(graph.offsets.begin(), graph.offsets.end(), graph.offsets.begin());
  graph.neighbors.assign(graph.offsets[n], 0);
  graph.lengths.assign(graph.offsets[n], 0);
  std::vector<int64_t> fill(graph.offsets.begin(), graph.offsets.end() - 1);
  for (const auto& [u, v] : edges) {
    const float length = static_cast<float>((graph.Position(u) - graph.Position(v)).norm());
    graph.neighbors[fill[u]] = v;
    graph.lengths[fill[u]++] = length;
    graph.neighbors[fill[v]] = u;
    graph.lengths[fill[v]++] = length;
  }
}

void BuildBuckets(RoadmapGraph& graph, const Eigen::Vector2d& area_min,
                  const Eigen::Vector2d& area_max, double bucket_size) {
  graph.bucket_origin = area_min;
  graph.bucket_size = bucket_size;
  graph.bucket_cols = std::max(1, static_cast<int>(std::ceil((area_max.x() - area_min.x()) / bucket_size)));
  graph.bucket_rows = std::max(1, static_cast<int>(std::ceil((area_max.y() - area_min.y()) / bucket_size)));
  const size_t buckets = static_cast<size_t>(graph.bucket_cols) * graph.bucket_rows;
  auto bucket_of = [&graph](const Milestone& m) {
    const int c = std::clamp(static_cast<int>((m.x - graph.bucket_origin.x()) / graph.bucket_size), 0,
                             graph.bucket_cols - 1);
    const int r = std::clamp(static_cast<int>((m.y - graph.bucket_origin.y()) / graph.bucket_size), 0,
                             graph.bucket_rows - 1);
    return static_cast<size_t>(r) * graph.bucket_cols + c;
  };
  graph.bucket_offsets.assign(buckets + 1, 0);
  for (const Milestone& m : graph.milestones) ++graph.bucket_offsets[bucket_of(m) + 1];
  std::partial_sum(graph.bucket_offsets.begin(), graph.bucket_offsets.end(),
                   graph.bucket_offsets.begin());
  graph.bucket_items.assign(graph.milestones.size(), 0);
  std::vector<int64_t> fill(graph.bucket_offsets.begin(), graph.bucket_offsets.end() - 1);
  for (size_t i = 0; i < graph.milestones.size(); ++i) {
    graph.bucket_items[fill[bucket_of(graph.milestones[i])]++] = static_cast<int32_t>(i);
  }
}

// Dijkstra over the graph from `source`: metres to every milestone (infinity if unreachable).
std::vector<float> GraphDistances(const RoadmapGraph& graph, int32_t source) {
  std::vector<float> d(graph.milestones.size(), std::numeric_limits<float>::infinity());
  using Entry = std::pair<float, int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  d[source] = 0;
  open.push({0.0f, source});
  while (!open.empty()) {
    const auto [du, u] = open.top();
    open.pop();
    if (du > d[u]) continue;
    for (int64_t j = graph.offsets[u]; j < graph.offsets[u + 1]; ++j) {
      const int32_t v = graph.neighbors[j];
      if (du + graph.lengths[j] < d[v]) {
        d[v] = du + graph.lengths[j];
        open.push({d[v], v});
      }
    }
  }
  return d;
}

// Farthest-point landmarks in the largest component.
void ChooseLandmarks(RoadmapGraph& graph, int count) {
  const size_t n = graph.milestones.size();
  graph.landmark_count = 0;
  graph.landmark_distance.clear();
  if (n == 0) return;
  // Landmarks serve the largest component (the building's main floor).
  std::vector<int32_t> size(graph.component_count, 0);
  for (int32_t c : graph.component) ++size[c];
  const int32_t largest = static_cast<int32_t>(std::max_element(size.begin(), size.end()) - size.begin());
  const int32_t first = static_cast<int32_t>(
      std::find(graph.component.begin(), graph.component.end(), largest) - graph.component.begin());
  std::vector<float> nearest(n, std::numeric_limits<float>::infinity());
  std::vector<float> d = GraphDistances(graph, first);
  for (int l = 0; l < count; ++l) {
    // The milestone farthest from the landmarks chosen so far (from `first` at the start).
    int32_t next = -1;
    float best = -1;
    const std::vector<float>& from = l == 0 ? d : nearest;
    for (size_t v = 0; v < n; ++v) {
      if (std::isfinite(from[v]) && from[v] > best) {
        best = from[v];
        next = static_cast<int32_t>(v);
      }
    }
    if (next < 0 || best <= 0) break;
    d = GraphDistances(graph, next);
    for (size_t v = 0; v < n; ++v) nearest[v] = std::min(nearest[v], d[v]);
    graph.landmark_distance.insert(graph.landmark_distance.end(), d.begin(), d.end());
    ++graph.landmark_count;
  }
}

}  // namespace

std::vector<int32_t> RoadmapGraph::Nearest(const Eigen::Vector2d& p, int k, double radius) const {
  std::vector<std::pair<double, int32_t>> found;
  if (bucket_cols == 0 || k <= 0) return {};
  const int c0 = std::max(0, static_cast<int>(std::floor((p.x() - radius - bucket_origin.x()) / bucket_size)));
  const int c1 = std::min(bucket_cols - 1, static_cast<int>(std::floor((p.x() + radius - bucket_origin.x()) / bucket_size)));
  const int r0 = std::max(0, static_cast<int>(std::floor((p.y() - radius - bucket_origin.y()) / bucket_size)));
  const int r1 = std::min(bucket_rows - 1, static_cast<int>(std::floor((p.y() + radius - bucket_origin.y()) / bucket_size)));
  const double r2 = radius * radius;
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      const size_t b = static_cast<size_t>(r) * bucket_cols + c;
      for (int64_t j = bucket_offsets[b]; j < bucket_offsets[b + 1]; ++j) {
        const int32_t id = bucket_items[j];
        const double d2 = (Position(id) - p).squaredNorm();
        if (d2 <= r2) found.push_back({d2, id});
      }
    }
  }
  const size_t keep = std::min(found.size(), static_cast<size_t>(k));
  std::partial_sort(found.begin(), found.begin() + keep, found.end());
  std::vector<int32_t> ids(keep);
  for (size_t i = 0; i < keep; ++i) ids[i] = found[i].second;
  return ids;
}

RoadmapGraph MakeRoadmapGraph(std::vector<Milestone> milestones,
                              std::vector<std::pair<int32_t, int32_t>> edges,
                              const Eigen::Vector2d& area_min, const Eigen::Vector2d& area_max,
                              double bucket_size) {
  RoadmapGraph graph;
  graph.milestones = std::move(milestones);
  for (auto& e : edges) {
    if (e.first > e.second) std::swap(e.first, e.second);
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::erase_if(edges, [](const auto& e) { return e.first == e.second; });
  BuildAdjacency(graph, edges);
  graph.component = ConnectedComponents(graph.milestones.size(), edges, &graph.component_count);
  BuildBuckets(graph, area_min, area_max, bucket_size);
  constexpr int kLandmarks = 12;
  if (!edges.empty()) ChooseLandmarks(graph, kLandmarks);
  return graph;
}

std::vector<std::pair<int32_t, int32_t>> EdgeList(const RoadmapGraph& graph) {
  std::vector<std::pair<int32_t, int32_t>> edges;
  edges.reserve(graph.edge_count());
  for (size_t u = 0; u < graph.milestones.size(); ++u) {
    for (int64_t j = graph.offsets[u]; j < graph.offsets[u + 1]; ++j) {
      if (graph.neighbors[j] > static_cast<int32_t>(u)) edges.push_back({static_cast<int32_t>(u), graph.neighbors[j]});
    }
  }
  return edges;
}

}  // namespace exomap::core::planning
