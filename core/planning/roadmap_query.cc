// Roadmap::Plan: joins start and goal to the graph, answers disconnected queries from the
// component ids, runs A* on the graph (never changing it) and shortens the result.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>

#include "core/planning/roadmap.h"

namespace exomap::core::planning {
namespace {

using Clock = std::chrono::steady_clock;

struct Link {
  int32_t milestone;
  float length;
};

// Milestones near p reachable from it by a valid straight motion, nearest first.
std::vector<Link> LinksOf(const Eigen::Vector2d& p, const RoadmapGraph& graph,
                          const FootprintChecker& checker, const PlannerOptions& options) {
  std::vector<Link> links;
  for (int32_t id : graph.Nearest(p, 3 * options.query_neighbors, options.query_radius)) {
    if (!checker.IsMotionValid(p, graph.Position(id))) continue;
    links.push_back({id, static_cast<float>((graph.Position(id) - p).norm())});
    if (static_cast<int>(links.size()) >= options.query_neighbors) break;
  }
  return links;
}

std::string Describe(const char* what, const Eigen::Vector2d& p) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << what << " (" << p.x() << ", " << p.y() << ")";
  return s.str();
}

// A* over the graph from the start links to a virtual goal node joined by the goal links.
// Returns the milestone ids of the best path, or nullopt when the deadline passed.
std::optional<std::vector<int32_t>> SearchGraph(const RoadmapGraph& graph,
                                                const std::vector<Link>& from,
                                                const std::vector<Link>& to,
                                                const Eigen::Vector2d& goal, Clock::time_point deadline,
                                                int64_t* expanded) {
  const int32_t n = static_cast<int32_t>(graph.milestones.size());
  const int32_t goal_node = n;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  std::vector<float> g(n + 1, kInf), to_goal(n, kInf);
  std::vector<int32_t> parent(n + 1, -1);
  std::vector<uint8_t> closed(n + 1, 0);
  for (const Link& l : to) to_goal[l.milestone] = l.length;
  // ALT bound per landmark: the graph distance to any goal link is at least the gap between
  // the landmark's distance to v and the range of its distances to the goal links.
  const int landmarks = graph.landmark_count;
  std::vector<float> lo(landmarks, kInf), hi(landmarks, -kInf);
  for (int l = 0; l < landmarks; ++l) {
    for (const Link& t : to) {
      const float d = graph.landmark_distance[static_cast<int64_t>(l) * n + t.milestone];
      lo[l] = std::min(lo[l], d);
      hi[l] = std::max(hi[l], d);
    }
  }
  auto h = [&](int32_t v) {
    if (v == goal_node) return 0.0f;
    float bound = static_cast<float>((graph.Position(v) - goal).norm());
    for (int l = 0; l < landmarks; ++l) {
      if (!std::isfinite(hi[l])) continue;  // the landmark lies in another component
      const float x = graph.landmark_distance[static_cast<int64_t>(l) * n + v];
      bound = std::max(bound, std::max(lo[l] - x, x - hi[l]));
    }
    return bound;
  };
  using Entry = std::pair<float, int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  for (const Link& l : from) {
    if (l.length < g[l.milestone]) {
      g[l.milestone] = l.length;
      open.push({l.length + h(l.milestone), l.milestone});
    }
  }
  auto relax = [&](int32_t u, int32_t v, float w) {
    if (closed[v] || g[u] + w >= g[v]) return;
    g[v] = g[u] + w;
    parent[v] = u;
    open.push({g[v] + h(v), v});
  };
  while (!open.empty()) {
    const int32_t u = open.top().second;
    open.pop();
    if (closed[u]) continue;
    closed[u] = 1;
    if (u == goal_node) break;
    if ((++*expanded & 63) == 0 && Clock::now() > deadline) return std::nullopt;
    if (to_goal[u] < kInf) relax(u, goal_node, to_goal[u]);
    for (int64_t j = graph.offsets[u]; j < graph.offsets[u + 1]; ++j) {
      relax(u, graph.neighbors[j], graph.lengths[j]);
    }
  }
  std::vector<int32_t> ids;
  if (!closed[goal_node]) return ids;
  for (int32_t v = parent[goal_node]; v != -1; v = parent[v]) ids.push_back(v);
  std::reverse(ids.begin(), ids.end());
  return ids;
}

double PathLength(const std::vector<Eigen::Vector2d>& points) {
  double length = 0;
  for (size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

}  // namespace

namespace {

// The lattice path from p to the nearest cell where is_goal holds (within max_cells cells),
// as points p, cell centres..., end_of(goal cell); nullopt unless every motion is valid.
template <typename IsGoal, typename EndOf>
std::optional<std::vector<Eigen::Vector2d>> LatticeChain(const GridAStar& lattice,
                                                         const FootprintChecker& checker,
                                                         const Eigen::Vector2d& p,
                                                         const IsGoal& is_goal, const EndOf& end_of,
                                                         int64_t max_cells) {
  const int radius = static_cast<int>(std::sqrt(static_cast<double>(max_cells)) / 2) + 1;
  const GridAStarResult path = lattice.SearchUntil(p, is_goal, max_cells, radius);
  if (!path.found) return std::nullopt;
  const terrain::GridGeometry& g = lattice.grid();
  const Eigen::Vector2i last = g.CellOf(path.path.back().x(), path.path.back().y());
  std::vector<Eigen::Vector2d> chain{p};
  chain.insert(chain.end(), path.path.begin(), path.path.end());
  chain.push_back(end_of(g.Index(last.x(), last.y())));
  for (size_t i = 1; i < chain.size(); ++i) {
    if (!checker.IsMotionValid(chain[i - 1], chain[i])) return std::nullopt;
  }
  return chain;
}

}  // namespace

int64_t Roadmap::LatticeReachCells() const {
  const double reach = 3 * options_.query_radius / grid_.grid.resolution;
  return static_cast<int64_t>(reach * reach);
}

std::optional<Roadmap::LatticeLink> Roadmap::LinkAlongLattice(const Eigen::Vector2d& p) const {
  if (!lattice_) return std::nullopt;
  int32_t milestone = -1;
  const auto chain = LatticeChain(
      *lattice_, checker_, p, [this](int64_t cell) { return occupant_[cell] >= 0; },
      [this, &milestone](int64_t cell) {
        milestone = occupant_[cell];
        return graph_.Position(milestone);
      },
      LatticeReachCells());
  if (!chain) return std::nullopt;
  LatticeLink link{milestone, 0, {chain->begin() + 1, chain->end() - 1}};
  for (size_t i = 1; i < chain->size(); ++i) link.length += ((*chain)[i] - (*chain)[i - 1]).norm();
  return link;
}

std::optional<std::vector<Eigen::Vector2d>> Roadmap::DirectAlongLattice(const Eigen::Vector2d& start,
                                                                        const Eigen::Vector2d& goal) const {
  if (!lattice_) return std::nullopt;
  const Eigen::Vector2i t = grid_.grid.CellOf(goal.x(), goal.y());
  if (!grid_.grid.Contains(t.x(), t.y())) return std::nullopt;
  const int64_t target = grid_.grid.Index(t.x(), t.y());
  return LatticeChain(
      *lattice_, checker_, start, [target](int64_t cell) { return cell == target; },
      [&goal](int64_t) { return goal; }, LatticeReachCells());
}

std::vector<Eigen::Vector2d> Roadmap::Shortcut(std::vector<Eigen::Vector2d> points) const {
  if (points.size() < 3) return points;
  const size_t last = points.size() - 1;
  auto valid = [&](size_t a, size_t b) { return checker_.IsMotionValid(points[a], points[b]); };
  std::vector<Eigen::Vector2d> out{points.front()};
  size_t i = 0;
  while (i < last) {
    // Gallop outwards from i while the straight motion stays valid, then bisect the gap
    // between the farthest valid and the first invalid point (consecutive points are valid).
    size_t good = i + 1, bad = last + 1;
    for (size_t step = 2; good < last; step *= 2) {
      const size_t probe = std::min(last, i + step);
      if (!valid(i, probe)) {
        bad = probe;
        break;
      }
      good = probe;
    }
    while (bad - good > 1 && bad <= last) {
      const size_t mid = (good + bad) / 2;
      (valid(i, mid) ? good : bad) = mid;
    }
    out.push_back(points[good]);
    i = good;
  }
  return out;
}

PlannedPath Roadmap::Plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                          Clock::time_point deadline) const {
  PlannedPath out;
  auto finish = [&out](PlanStatus status, std::string message) {
    out.status = status;
    out.message = std::move(message);
    return out;
  };
  if (!checker_.IsValidAtSomeYaw(start.x(), start.y())) {
    return finish(PlanStatus::kStartNotTraversable,
                  Describe("the body does not fit on walkable ground at the start", start));
  }
  if (!checker_.IsValidAtSomeYaw(goal.x(), goal.y())) {
    return finish(PlanStatus::kGoalNotTraversable,
                  Describe("the body does not fit on walkable ground at the goal", goal));
  }
  if (Clock::now() > deadline) {
    return finish(PlanStatus::kDeadlineExceeded, "the deadline had passed before planning began");
  }
  std::vector<Eigen::Vector2d> points{start, goal};
  if (!checker_.IsMotionValid(start, goal)) {
    std::vector<Link> from = LinksOf(start, graph_, checker_, options_);
    std::vector<Link> to = LinksOf(goal, graph_, checker_, options_);
    std::vector<Eigen::Vector2d> from_via, to_via;  // lattice detours when nothing is in sight
    if (from.empty() || to.empty()) {
      if (auto direct = DirectAlongLattice(start, goal)) {  // both in a pocket without milestones
        points = Shortcut(std::move(*direct));
        out.status = PlanStatus::kOk;
        out.length = PathLength(points);
        out.waypoints = ToWaypoints(points);
        return out;
      }
    }
    if (from.empty()) {
      if (const auto link = LinkAlongLattice(start)) {
        from.push_back({link->milestone, static_cast<float>(link->length)});
        from_via = link->via;
      }
    }
    if (to.empty()) {
      if (const auto link = LinkAlongLattice(goal)) {
        to.push_back({link->milestone, static_cast<float>(link->length)});
        to_via = link->via;
      }
    }
    if (from.empty() || to.empty()) {
      return finish(PlanStatus::kDisconnected,
                    Describe(from.empty() ? "no roadmap milestone is in reach of the start"
                                          : "no roadmap milestone is in reach of the goal",
                             from.empty() ? start : goal));
    }
    std::vector<Link> shared_from;  // start links in a component some goal link shares
    for (const Link& f : from) {
      const int32_t c = graph_.component[f.milestone];
      if (std::any_of(to.begin(), to.end(),
                      [&](const Link& t) { return graph_.component[t.milestone] == c; })) {
        shared_from.push_back(f);
      }
    }
    if (shared_from.empty()) {
      return finish(PlanStatus::kDisconnected,
                    "start and goal lie in parts of the map no walkable route joins");
    }
    const auto ids = SearchGraph(graph_, shared_from, to, goal, deadline, &out.expanded);
    if (!ids) return finish(PlanStatus::kDeadlineExceeded, "the deadline passed during the search");
    points.assign(1, start);
    points.insert(points.end(), from_via.begin(), from_via.end());
    for (int32_t id : *ids) points.push_back(graph_.Position(id));
    points.insert(points.end(), to_via.rbegin(), to_via.rend());
    points.push_back(goal);
    if (options_.shortcut && Clock::now() < deadline) points = Shortcut(std::move(points));
  }
  out.status = PlanStatus::kOk;
  out.length = PathLength(points);
  out.waypoints = ToWaypoints(points);
  return out;
}

}  // namespace exomap::core::planning
