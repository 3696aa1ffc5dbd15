#include "core/planning/cell_sampler.h"

#include <algorithm>
#include <cmath>

namespace exomap::core::planning {

CellSampler::CellSampler(const NavigationGrid& nav, const PlannerOptions& options,
                         const std::vector<Region>* regions)
    : nav_(nav),
      narrow_share_(options.narrow_sample_share),
      circum_(options.CircumRadius()),
      in_(options.InRadius()),
      slack_(0.5 * std::sqrt(2.0) * nav.grid.resolution) {
  const terrain::GridGeometry& g = nav.grid;
  if (regions == nullptr) {
    for (int row = 0; row < g.height; ++row) {
      for (int col = 0; col < g.width; ++col) AddCell(col, row);
    }
    return;
  }
  std::vector<uint8_t> seen(g.cell_count(), 0);
  for (const Region& region : *regions) {
    const Eigen::Vector2i lo = g.CellOf(region.first.x(), region.first.y());
    const Eigen::Vector2i hi = g.CellOf(region.second.x(), region.second.y());
    for (int row = std::max(0, lo.y()); row <= std::min(g.height - 1, hi.y()); ++row) {
      for (int col = std::max(0, lo.x()); col <= std::min(g.width - 1, hi.x()); ++col) {
        if (seen[g.Index(col, row)]++) continue;
        AddCell(col, row);
      }
    }
  }
}

void CellSampler::AddCell(int col, int row) {
  const int64_t i = nav_.grid.Index(col, row);
  if (!nav_.free[i]) return;
  const double c = nav_.clearance[i];
  if (c + slack_ < in_) return;  // the footprint can never fit here
  (c - slack_ > circum_ ? wide_ : narrow_).push_back(i);
}

std::optional<Milestone> CellSampler::Sample(std::mt19937& rng, const FootprintChecker& checker,
                                             int attempts) const {
  if (narrow_.empty() && wide_.empty()) return std::nullopt;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const terrain::GridGeometry& g = nav_.grid;
  for (int a = 0; a < attempts; ++a) {
    const bool narrow = wide_.empty() || (!narrow_.empty() && unit(rng) < narrow_share_);
    const std::vector<int64_t>& cells = narrow ? narrow_ : wide_;
    const int64_t i = cells[std::min<size_t>(cells.size() - 1, unit(rng) * cells.size())];
    Milestone m;
    m.x = g.origin.x() + (i % g.width + unit(rng)) * g.resolution;
    m.y = g.origin.y() + (i / g.width + unit(rng)) * g.resolution;
    m.yaw = (2 * unit(rng) - 1) * M_PI;
    if (checker.IsValid(m.x, m.y, m.yaw)) return m;
  }
  return std::nullopt;
}

}  // namespace exomap::core::planning
