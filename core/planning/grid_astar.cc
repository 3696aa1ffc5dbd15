#include "core/planning/grid_astar.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace exomap::core::planning {
namespace {

constexpr int kDc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDr[8] = {0, 0, 1, -1, 1, -1, 1, -1};

// Octile distance in cells: the 8-connected optimum without obstacles.
double Octile(int dc, int dr) {
  const double a = std::abs(dc), b = std::abs(dr);
  return std::max(a, b) + (std::sqrt(2.0) - 1.0) * std::min(a, b);
}

}  // namespace

GridAStar::GridAStar(const NavigationGrid& nav, const PlannerOptions& options) : grid_(nav.grid) {
  axis_ok_.assign(grid_.cell_count(), 0);
  diagonal_ok_.assign(grid_.cell_count(), 0);
  ComputeMasks(nav, options, 0, 0, grid_.width - 1, grid_.height - 1);
}

GridAStar::GridAStar(const GridAStar& previous, const NavigationGrid& nav,
                     const PlannerOptions& options,
                     const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& changed)
    : grid_(previous.grid_), axis_ok_(previous.axis_ok_), diagonal_ok_(previous.diagonal_ok_) {
  const double reach = options.CircumRadius() + grid_.resolution;
  for (const auto& [a, b] : changed) {
    const Eigen::Vector2i lo = grid_.CellOf(std::min(a.x(), b.x()) - reach, std::min(a.y(), b.y()) - reach);
    const Eigen::Vector2i hi = grid_.CellOf(std::max(a.x(), b.x()) + reach, std::max(a.y(), b.y()) + reach);
    ComputeMasks(nav, options, lo.x(), lo.y(), hi.x(), hi.y());
  }
}

void GridAStar::ComputeMasks(const NavigationGrid& nav, const PlannerOptions& options, int col0,
                             int row0, int col1, int row1) {
  const FootprintChecker checker(nav, options);
  for (int row = std::max(0, row0); row <= std::min(grid_.height - 1, row1); ++row) {
    for (int col = std::max(0, col0); col <= std::min(grid_.width - 1, col1); ++col) {
      const int64_t i = grid_.Index(col, row);
      const Eigen::Vector2d c = grid_.CenterOf(col, row);
      axis_ok_[i] = nav.free[i] && checker.IsValid(c.x(), c.y(), 0.0);
      diagonal_ok_[i] = nav.free[i] && checker.IsValid(c.x(), c.y(), M_PI / 4);
    }
  }
}

bool GridAStar::IsStandable(const Eigen::Vector2d& p) const {
  const Eigen::Vector2i c = grid_.CellOf(p.x(), p.y());
  if (!grid_.Contains(c.x(), c.y())) return false;
  const int64_t i = grid_.Index(c.x(), c.y());
  return axis_ok_[i] || diagonal_ok_[i];
}

std::vector<int32_t> GridAStar::Components() const {
  std::vector<int32_t> label(grid_.cell_count(), -1);
  std::vector<int64_t> stack;
  int32_t next = 0;
  for (int64_t seed = 0; seed < grid_.cell_count(); ++seed) {
    if (label[seed] >= 0 || !(axis_ok_[seed] || diagonal_ok_[seed])) continue;
    label[seed] = next;
    stack.push_back(seed);
    while (!stack.empty()) {
      const int64_t u = stack.back();
      stack.pop_back();
      const int uc = static_cast<int>(u % grid_.width), ur = static_cast<int>(u / grid_.width);
      for (int k = 0; k < 8; ++k) {
        if (!grid_.Contains(uc + kDc[k], ur + kDr[k])) continue;
        const int64_t v = grid_.Index(uc + kDc[k], ur + kDr[k]);
        const auto& ok = k >= 4 ? diagonal_ok_ : axis_ok_;
        if (label[v] >= 0 || !ok[u] || !ok[v]) continue;
        label[v] = next;
        stack.push_back(v);
      }
    }
    ++next;
  }
  return label;
}

template <typename Heuristic, typename IsGoal>
GridAStarResult GridAStar::Search(int64_t source, const Heuristic& heuristic, const IsGoal& is_goal,
                                  int64_t max_expanded, std::chrono::steady_clock::time_point deadline,
                                  int radius_cells) const {
  GridAStarResult result;
  // The search stays inside a window of radius_cells around the source (0: the whole grid);
  // its arrays are the window's size.
  const int sc = static_cast<int>(source % grid_.width), sr = static_cast<int>(source / grid_.width);
  const int c0 = radius_cells > 0 ? std::max(0, sc - radius_cells) : 0;
  const int r0 = radius_cells > 0 ? std::max(0, sr - radius_cells) : 0;
  const int c1 = radius_cells > 0 ? std::min(grid_.width - 1, sc + radius_cells) : grid_.width - 1;
  const int r1 = radius_cells > 0 ? std::min(grid_.height - 1, sr + radius_cells) : grid_.height - 1;
  const int w = c1 - c0 + 1;
  const int64_t n = static_cast<int64_t>(w) * (r1 - r0 + 1);
  auto local = [&](int c, int r) { return static_cast<int64_t>(r - r0) * w + (c - c0); };
  std::vector<float> g(n, std::numeric_limits<float>::infinity());
  std::vector<int32_t> parent(n, -1);
  std::vector<uint8_t> closed(n, 0);
  using Entry = std::pair<float, int32_t>;  // f, local cell
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const int64_t local_source = local(sc, sr);
  g[local_source] = 0;
  open.push({static_cast<float>(heuristic(sc, sr)), static_cast<int32_t>(local_source)});
  int64_t reached = -1;
  while (!open.empty()) {
    const int32_t u = open.top().second;
    open.pop();
    if (closed[u]) continue;
    closed[u] = 1;
    const int uc = c0 + static_cast<int>(u % w), ur = r0 + static_cast<int>(u / w);
    const int64_t gu = grid_.Index(uc, ur);
    if (is_goal(gu)) {
      reached = u;
      break;
    }
    if (++result.expanded >= max_expanded) return result;
    if ((result.expanded & 1023) == 0 && std::chrono::steady_clock::now() > deadline) return result;
    for (int k = 0; k < 8; ++k) {
      const int vc = uc + kDc[k], vr = ur + kDr[k];
      if (vc < c0 || vc > c1 || vr < r0 || vr > r1) continue;
      const int64_t gv = grid_.Index(vc, vr);
      const int64_t v = local(vc, vr);
      const auto& ok = k >= 4 ? diagonal_ok_ : axis_ok_;
      if (closed[v] || !ok[gu] || !ok[gv]) continue;
      const float candidate = g[u] + (k >= 4 ? static_cast<float>(std::sqrt(2.0)) : 1.0f);
      if (candidate >= g[v]) continue;
      g[v] = candidate;
      parent[v] = u;
      open.push({candidate + static_cast<float>(heuristic(vc, vr)), static_cast<int32_t>(v)});
    }
  }
  if (reached < 0) return result;
  result.found = true;
  result.length = g[reached] * grid_.resolution;
  for (int64_t c = reached; c != -1; c = c == local_source ? -1 : parent[c]) {
    result.path.push_back(grid_.CenterOf(c0 + static_cast<int>(c % w), r0 + static_cast<int>(c / w)));
  }
  std::reverse(result.path.begin(), result.path.end());
  return result;
}

GridAStarResult GridAStar::Plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                                std::chrono::steady_clock::time_point deadline) const {
  if (!IsStandable(start) || !IsStandable(goal)) return {};
  const Eigen::Vector2i s = grid_.CellOf(start.x(), start.y());
  const Eigen::Vector2i t = grid_.CellOf(goal.x(), goal.y());
  const int64_t target = grid_.Index(t.x(), t.y());
  return Search(
      grid_.Index(s.x(), s.y()), [&t](int c, int r) { return Octile(t.x() - c, t.y() - r); },
      [target](int64_t cell) { return cell == target; }, std::numeric_limits<int64_t>::max(),
      deadline, 0);
}

GridAStarResult GridAStar::SearchUntil(const Eigen::Vector2d& start,
                                       const std::function<bool(int64_t)>& is_goal,
                                       int64_t max_expanded, int radius_cells) const {
  if (!IsStandable(start)) return {};
  const Eigen::Vector2i s = grid_.CellOf(start.x(), start.y());
  return Search(grid_.Index(s.x(), s.y()), [](int, int) { return 0.0; }, is_goal, max_expanded,
                std::chrono::steady_clock::time_point::max(), radius_cells);
}

}  // namespace exomap::core::planning
