#include "core/planning/prm_builder.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/util/Exception.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/planning/cell_sampler.h"

namespace exomap::core::planning {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using SE2 = ob::SE2StateSpace::StateType;

Eigen::Vector2d XY(const ob::State* s) {
  const auto* p = s->as<SE2>();
  return {p->getX(), p->getY()};
}

// Straight motions walked at the heading of travel (FootprintChecker::IsMotionValid).
class FootprintMotionValidator : public ob::MotionValidator {
 public:
  FootprintMotionValidator(ob::SpaceInformation* si, const FootprintChecker& checker, double step)
      : ob::MotionValidator(si), checker_(checker), step_(step) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = checker_.IsMotionValid(XY(s1), XY(s2));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const Eigen::Vector2d a = XY(s1), b = XY(s2);
    const double length = (b - a).norm();
    const double yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
    const int steps = std::max(1, static_cast<int>(std::ceil(length / step_)));
    for (int i = 0; i <= steps; ++i) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / steps);
      if (checker_.IsValid(p.x(), p.y(), yaw)) continue;
      last_valid.second = std::max(0, i - 1) / static_cast<double>(steps);
      if (last_valid.first != nullptr) {
        si_->getStateSpace()->interpolate(s1, s2, last_valid.second, last_valid.first);
      }
      ++invalid_;
      return false;
    }
    ++valid_;
    return true;
  }

 private:
  const FootprintChecker& checker_;
  double step_;
};

// OMPL's sampler interface over CellSampler.
class CellValidStateSampler : public ob::ValidStateSampler {
 public:
  CellValidStateSampler(const ob::SpaceInformation* si, const CellSampler& cells,
                        const FootprintChecker& checker, unsigned seed)
      : ob::ValidStateSampler(si), cells_(cells), checker_(checker), rng_(seed) {
    name_ = "exomap_cells";
  }

  bool sample(ob::State* state) override {
    const std::optional<Milestone> m = cells_.Sample(rng_, checker_, static_cast<int>(attempts_));
    if (!m) return false;
    auto* p = state->as<SE2>();
    p->setXY(m->x, m->y);
    p->setYaw(m->yaw);
    return true;
  }

  bool sampleNear(ob::State* state, const ob::State* near, double distance) override {
    return sample(state);
  }

 private:
  const CellSampler& cells_;
  const FootprintChecker& checker_;
  std::mt19937 rng_;
};

RoadmapGraph ExtractGraph(const og::PRM& prm, const terrain::GridGeometry& grid) {
  const og::PRM::Graph& g = prm.getRoadmap();
  const auto state_of = boost::get(og::PRM::vertex_state_t(), g);
  std::vector<Milestone> milestones;
  milestones.reserve(boost::num_vertices(g));
  for (auto [v, end] = boost::vertices(g); v != end; ++v) {
    const auto* p = state_of[*v]->as<SE2>();
    milestones.push_back({p->getX(), p->getY(), p->getYaw()});
  }
  std::vector<std::pair<int32_t, int32_t>> edges;
  edges.reserve(boost::num_edges(g));
  for (auto [e, end] = boost::edges(g); e != end; ++e) {
    edges.push_back({static_cast<int32_t>(boost::source(*e, g)),
                     static_cast<int32_t>(boost::target(*e, g))});
  }
  const Region area = GridArea(grid);
  return MakeRoadmapGraph(std::move(milestones), std::move(edges), area.first, area.second,
                          kBucketSize);
}

}  // namespace

Region GridArea(const terrain::GridGeometry& grid) {
  return {grid.origin, grid.origin + Eigen::Vector2d(grid.width, grid.height) * grid.resolution};
}

std::shared_ptr<ob::SpaceInformation> MakeFootprintSpace(const NavigationGrid& nav,
                                                         const FootprintChecker& checker,
                                                         const CellSampler& cells, unsigned seed) {
  auto space = std::make_shared<ob::SE2StateSpace>();
  const Region area = GridArea(nav.grid);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, area.first.x());
  bounds.setLow(1, area.first.y());
  bounds.setHigh(0, area.second.x());
  bounds.setHigh(1, area.second.y());
  space->setBounds(bounds);
  space->setLongestValidSegmentFraction(nav.grid.resolution / space->getMaximumExtent());
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&checker](const ob::State* s) {
    const auto* p = s->as<SE2>();
    return checker.IsValid(p->getX(), p->getY(), p->getYaw());
  });
  si->setMotionValidator(
      std::make_shared<FootprintMotionValidator>(si.get(), checker, nav.grid.resolution));
  si->setValidStateSamplerAllocator([&cells, &checker, seed](const ob::SpaceInformation* s) {
    return std::make_shared<CellValidStateSampler>(s, cells, checker, seed);
  });
  si->setup();
  return si;
}

StatusOr<RoadmapGraph> BuildPrmGraph(const NavigationGrid& nav, const FootprintChecker& checker,
                                     const PlannerOptions& options) {
  if (nav.grid.cell_count() == 0) return InvalidArgument("the navigation grid is empty");
  const CellSampler cells(nav, options);
  if (cells.candidate_cells() == 0) {
    return InvalidArgument("no cell of the map is wide enough for the body's footprint");
  }
  try {
    const auto si = MakeFootprintSpace(nav, checker, cells, options.seed);
    og::PRM prm(si);
    prm.setProblemDefinition(std::make_shared<ob::ProblemDefinition>(si));  // before setup
    prm.setMaxNearestNeighbors(options.roadmap_neighbors);
    prm.setup();
    const auto max_milestones = static_cast<unsigned long>(options.max_milestones);
    const ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
        ob::timedPlannerTerminationCondition(options.roadmap_seconds),
        ob::PlannerTerminationCondition(
            [&prm, max_milestones] { return prm.milestoneCount() >= max_milestones; }));
    prm.constructRoadmap(ptc);
    return ExtractGraph(prm, nav.grid);
  } catch (const std::exception& e) {
    return Internal(std::string("OMPL PRM failed: ") + e.what());
  }
}

}  // namespace exomap::core::planning
