#include "core/planning/lattice_bridge.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <unordered_map>

#include "core/common/union_find.h"

namespace exomap::core::planning {
namespace {

// The chain shortened greedily; nullopt when some step of it is not a valid motion.
std::optional<std::vector<Eigen::Vector2d>> ValidShortChain(const std::vector<Eigen::Vector2d>& chain,
                                                            const FootprintChecker& checker) {
  std::vector<Eigen::Vector2d> out{chain.front()};
  size_t i = 0;
  while (i + 1 < chain.size()) {
    if (!checker.IsMotionValid(chain[i], chain[i + 1])) return std::nullopt;
    size_t j = i + 1;
    while (j + 1 < chain.size() && checker.IsMotionValid(chain[i], chain[j + 1])) ++j;
    out.push_back(chain[j]);
    i = j;
  }
  return out;
}

struct Bridger {
  const GridAStar& lattice;
  const FootprintChecker& checker;
  std::vector<Milestone>& milestones;
  std::vector<std::pair<int32_t, int32_t>>& edges;
  UnionFind sets;
  std::vector<int32_t> occupant;  // per cell: a milestone standing on it, or -1
  BridgeStats stats;

  // Joins x's set to the nearest milestone of another set along the lattice.
  bool BridgeFrom(int32_t x) {
    const terrain::GridGeometry& g = lattice.grid();
    const Eigen::Vector2d from(milestones[x].x, milestones[x].y);
    const int32_t own = sets.Find(x);
    auto other_set = [&](int64_t cell) {
      return occupant[cell] >= 0 && sets.Find(occupant[cell]) != own;
    };
    constexpr int kNearCells = 100;  // a 10 m window first, the whole grid if that fails
    GridAStarResult path = lattice.SearchUntil(from, other_set, g.cell_count(), kNearCells);
    if (!path.found) path = lattice.SearchUntil(from, other_set, g.cell_count());
    if (!path.found) return false;
    const Eigen::Vector2d last = path.path.back();
    const Eigen::Vector2i c = g.CellOf(last.x(), last.y());
    const int32_t to = occupant[g.Index(c.x(), c.y())];
    std::vector<Eigen::Vector2d> chain{from};
    chain.insert(chain.end(), path.path.begin(), path.path.end());
    chain.push_back({milestones[to].x, milestones[to].y});
    const auto shortened = ValidShortChain(chain, checker);
    if (!shortened) return false;
    int32_t previous = x;
    for (size_t i = 1; i + 1 < shortened->size(); ++i) {
      const Eigen::Vector2d d = (*shortened)[i + 1] - (*shortened)[i];
      milestones.push_back({(*shortened)[i].x(), (*shortened)[i].y(), std::atan2(d.y(), d.x())});
      sets.Add();
      const int32_t id = static_cast<int32_t>(milestones.size() - 1);
      edges.push_back({previous, id});
      sets.Unite(previous, id);
      previous = id;
      ++stats.milestones_added;
    }
    edges.push_back({previous, to});
    sets.Unite(previous, to);
    ++stats.bridges;
    return true;
  }
};

}  // namespace

BridgeStats BridgeComponents(const GridAStar& lattice, const FootprintChecker& checker,
                             std::vector<Milestone>& milestones,
                             std::vector<std::pair<int32_t, int32_t>>& edges) {
  const terrain::GridGeometry& g = lattice.grid();
  Bridger b{lattice, checker, milestones, edges, UnionFind(milestones.size()),
            std::vector<int32_t>(g.cell_count(), -1), {}};
  for (const auto& [u, v] : edges) b.sets.Unite(u, v);
  const std::vector<int32_t> label = lattice.Components();
  // Milestones on lattice cells, grouped by lattice component.
  std::vector<std::vector<int32_t>> by_label;
  const size_t original = milestones.size();
  for (size_t i = 0; i < original; ++i) {
    const Eigen::Vector2i c = g.CellOf(milestones[i].x, milestones[i].y);
    if (!g.Contains(c.x(), c.y())) continue;
    const int64_t cell = g.Index(c.x(), c.y());
    if (label[cell] < 0) continue;
    if (b.occupant[cell] < 0) b.occupant[cell] = static_cast<int32_t>(i);
    if (static_cast<size_t>(label[cell]) >= by_label.size()) by_label.resize(label[cell] + 1);
    by_label[label[cell]].push_back(static_cast<int32_t>(i));
  }
  for (const std::vector<int32_t>& group : by_label) {
    if (group.size() < 2) continue;
    // Repeat until one set holds the group, or a pass joins nothing.
    for (bool progress = true; progress;) {
      progress = false;
      const int32_t main = b.sets.Find(group.front());
      constexpr int kAttemptsPerSet = 3;
      std::unordered_map<int32_t, int> failures;  // by set root
      for (int32_t x : group) {
        const int32_t root = b.sets.Find(x);
        if (root == b.sets.Find(main) || failures[root] >= kAttemptsPerSet) continue;
        if (b.BridgeFrom(x)) {
          progress = true;
        } else {
          ++failures[root];
        }
      }
      if (!progress) {
        for (const auto& [root, count] : failures) b.stats.unresolved += count >= kAttemptsPerSet;
      }
    }
  }
  return b.stats;
}

}  // namespace exomap::core::planning
