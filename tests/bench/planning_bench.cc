// Path planning on the Willow Garage floor (1165 x 945 cells at 5 cm, 58 x 47 m; free pixels
// walkable, occupied and unknown not), body footprint 0.5 x 0.5 m. In one run:
//   BM_GridAStar     8-connected A* on the footprint-inflated grid (baseline and oracle)
//   BM_RoadmapPlan   Roadmap::Plan on the kept roadmap, the same 1,000 queries (with the
//                    latency of the unreachable ones apart: unreachable_*_ms)
//   BM_OmplPrmSolve  OMPL 1.5's PRM::solve on a kept roadmap (the first kOmplQueries)
//   BM_Repair / BM_Rebuild  a 2 x 2 m block dropped into a corridor
// Queries: start and goal uniform over the cells the body fits on; every fourth goal is
// drawn from another connected part of the floor than its start (unreachable).
//   build/bench/planning_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/util/Console.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <fstream>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "core/common/stopwatch.h"
#include "core/planning/cell_sampler.h"
#include "core/planning/grid_astar.h"
#include "core/planning/prm_builder.h"
#include "core/planning/roadmap.h"
#include "tests/missing_data.h"

namespace exomap::core::planning {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kQueries = 1000;
constexpr int kOmplQueries = 200;
constexpr double kOmplSeconds = 1.0;

// CPU time of the calling thread: what a quiet machine would show as latency.
double CpuMs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double RssMb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1 << 20);
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * v.size()))];
}

NavigationGrid LoadWillow() {
  const cv::Mat image = cv::imread(
      (exomap::testing::RealData() / "worlds/willow/willow-full-0.05.pgm").string(), cv::IMREAD_GRAYSCALE);
  terrain::GridGeometry g;
  g.resolution = 0.05;
  g.width = image.cols;
  g.height = image.rows;
  std::vector<uint8_t> free(g.cell_count(), 0);
  for (int row = 0; row < g.height; ++row) {  // image row 0 is the top (largest y)
    for (int col = 0; col < g.width; ++col) free[g.Index(col, g.height - 1 - row)] = image.at<uint8_t>(row, col) >= 250;
  }
  return MakeNavigationGrid(g, std::move(free));
}

PlannerOptions WillowOptions() {
  PlannerOptions options;
  options.max_milestones = 12000;
  options.roadmap_seconds = 60;
  return options;
}

struct Query {
  Eigen::Vector2d start, goal;
};

struct World {
  NavigationGrid nav;
  std::unique_ptr<GridAStar> astar;
  std::vector<int32_t> components;
  std::vector<Query> queries;
  std::unique_ptr<Roadmap> roadmap;
  std::vector<GridAStarResult> optimum;  // per query
  std::vector<double> astar_ms, astar_cpu_ms;
};

std::vector<Query> MakeQueries(const NavigationGrid& nav, const std::vector<int32_t>& label) {
  std::vector<int64_t> cells;
  for (int64_t i = 0; i < nav.grid.cell_count(); ++i) {
    if (label[i] >= 0) cells.push_back(i);
  }
  std::mt19937 rng(42);
  std::uniform_int_distribution<size_t> pick(0, cells.size() - 1);
  auto center = [&nav](int64_t i) {
    return nav.grid.CenterOf(static_cast<int>(i % nav.grid.width), static_cast<int>(i / nav.grid.width));
  };
  std::vector<Query> queries;
  while (static_cast<int>(queries.size()) < kQueries) {
    const int64_t s = cells[pick(rng)];
    int64_t g = cells[pick(rng)];
    if (queries.size() % 4 == 3) {
      while (label[g] == label[s]) g = cells[pick(rng)];
    }
    queries.push_back({center(s), center(g)});
  }
  return queries;
}

World& TheWorld() {
  static World* world = [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    auto w = new World;
    w->nav = LoadWillow();
    w->astar = std::make_unique<GridAStar>(w->nav, WillowOptions());
    w->components = w->astar->Components();
    w->queries = MakeQueries(w->nav, w->components);
    auto roadmap = Roadmap::Build(w->nav, nullptr, WillowOptions());
    if (!roadmap.ok()) std::abort();
    w->roadmap = std::move(roadmap).value();
    for (const Query& q : w->queries) {
      const Stopwatch watch;
      const double c0 = CpuMs();
      w->optimum.push_back(w->astar->Plan(q.start, q.goal));
      w->astar_cpu_ms.push_back(CpuMs() - c0);
      w->astar_ms.push_back(watch.Milliseconds());
    }
    return w;
  }();
  return *world;
}

void SetLatencyCounters(benchmark::State& state, const std::vector<double>& ms,
                        const std::vector<double>& cpu_ms) {
  state.counters["p50_cpu_ms"] = Percentile(cpu_ms, 0.5);
  state.counters["p99_cpu_ms"] = Percentile(cpu_ms, 0.99);
  state.counters["p50_ms"] = Percentile(ms, 0.5);
  state.counters["p99_ms"] = Percentile(ms, 0.99);
  state.counters["max_ms"] = Percentile(ms, 1.0);
  state.counters["queries"] = static_cast<double>(ms.size());
}

void BM_GridAStar(benchmark::State& state) {
  World& w = TheWorld();
  for (auto _ : state) {
  }
  int found = 0;
  for (const auto& r : w.optimum) found += r.found;
  SetLatencyCounters(state, w.astar_ms, w.astar_cpu_ms);
  state.counters["reachable"] = found;
}
BENCHMARK(BM_GridAStar)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_RoadmapPlan(benchmark::State& state) {
  World& w = TheWorld();
  std::vector<double> ms, cpu_ms, ratio;
  std::vector<double> unreachable_ms, unreachable_cpu_ms;  // goals A* cannot reach either
  int ok = 0, disconnected = 0, missed = 0, extra = 0;
  const double rss0 = RssMb();
  const int64_t milestones0 = w.roadmap->stats().milestones;
  for (auto _ : state) {
    for (size_t i = 0; i < w.queries.size(); ++i) {
      const Stopwatch watch;
      const double c0 = CpuMs();
      const PlannedPath path = w.roadmap->Plan(w.queries[i].start, w.queries[i].goal,
                                               Clock::now() + std::chrono::seconds(1));
      cpu_ms.push_back(CpuMs() - c0);
      ms.push_back(watch.Milliseconds());
      if (!w.optimum[i].found) {
        unreachable_ms.push_back(ms.back());
        unreachable_cpu_ms.push_back(cpu_ms.back());
      }
      if (std::getenv("PLANNING_BENCH_DEBUG") && cpu_ms.back() > 2.5) {
        fprintf(stderr, "slow %zu %.2f ms cpu: %s, %zu waypoints, %ld expanded, %.1f m\n", i, cpu_ms.back(),
                PlanStatusName(path.status), path.waypoints.size(), static_cast<long>(path.expanded), path.length);
      }
      ok += path.status == PlanStatus::kOk;
      disconnected += path.status == PlanStatus::kDisconnected;
      if (w.optimum[i].found && path.status != PlanStatus::kOk) {
        ++missed;
        if (std::getenv("PLANNING_BENCH_DEBUG")) {
          fprintf(stderr, "missed %zu (%.2f %.2f)->(%.2f %.2f) astar %.2f m: %s: %s\n", i, w.queries[i].start.x(), w.queries[i].start.y(), w.queries[i].goal.x(), w.queries[i].goal.y(), w.optimum[i].length, PlanStatusName(path.status), path.message.c_str());
        }
      }
      if (!w.optimum[i].found && path.status == PlanStatus::kOk) ++extra;
      if (w.optimum[i].found && path.status == PlanStatus::kOk && w.optimum[i].length > 0.5) {
        ratio.push_back(path.length / w.optimum[i].length);
      }
    }
  }
  SetLatencyCounters(state, ms, cpu_ms);
  state.counters["ok"] = ok;
  state.counters["disconnected"] = disconnected;
  state.counters["missed_vs_astar"] = missed;    // A* found a path, the roadmap did not
  state.counters["extra_vs_astar"] = extra;      // the roadmap found one A* did not
  // How fast an unreachable goal is answered (from the components, without a search): the
  // figure tests/core/planning/roadmap_test's UnreachableGoalIsAnsweredAtOnce used to assert.
  state.counters["unreachable_p50_ms"] = Percentile(unreachable_ms, 0.5);
  state.counters["unreachable_max_ms"] = Percentile(unreachable_ms, 1.0);
  state.counters["unreachable_max_cpu_ms"] = Percentile(unreachable_cpu_ms, 1.0);
  state.counters["len_ratio_mean"] = ratio.empty() ? 0 : std::accumulate(ratio.begin(), ratio.end(), 0.0) / ratio.size();
  state.counters["len_ratio_p99"] = Percentile(ratio, 0.99);
  state.counters["len_over_5pct"] = std::count_if(ratio.begin(), ratio.end(), [](double r) { return r > 1.05; });
  state.counters["rss_growth_mb"] = RssMb() - rss0;
  state.counters["milestones_added"] = static_cast<double>(w.roadmap->stats().milestones - milestones0);
  state.counters["milestones"] = static_cast<double>(w.roadmap->stats().milestones);
  state.counters["build_s"] = w.roadmap->stats().build_seconds;
  state.counters["bridges"] = static_cast<double>(w.roadmap->stats().bridges);
  state.counters["components"] = static_cast<double>(w.roadmap->stats().components);
}
BENCHMARK(BM_RoadmapPlan)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_OmplPrmSolve(benchmark::State& state) {
  namespace ob = ompl::base;
  namespace og = ompl::geometric;
  World& w = TheWorld();
  const PlannerOptions options = WillowOptions();
  const FootprintChecker checker(w.nav, options);
  const CellSampler cells(w.nav, options);
  const auto si = MakeFootprintSpace(w.nav, checker, cells, options.seed);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  og::PRM prm(si);
  prm.setProblemDefinition(pdef);
  prm.setup();
  const Stopwatch build_watch;
  prm.constructRoadmap(ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(options.roadmap_seconds),
      ob::PlannerTerminationCondition([&prm, &options] {
        return prm.milestoneCount() >= static_cast<unsigned long>(options.max_milestones);
      })));
  const double build_s = build_watch.Seconds();
  const int64_t milestones0 = prm.milestoneCount();
  std::vector<double> ms, cpu_ms, unreachable_ms;
  int exact = 0;
  const double rss0 = RssMb();
  auto to_state = [&](const Eigen::Vector2d& p, ob::ScopedState<ob::SE2StateSpace>& s) {
    double yaw = 0;
    for (int k = 0; k < 18 && !checker.IsValid(p.x(), p.y(), yaw); ++k) yaw = k * M_PI / 36;
    s->setXY(p.x(), p.y());
    s->setYaw(yaw);
  };
  for (auto _ : state) {
    for (int i = 0; i < kOmplQueries; ++i) {
      ob::ScopedState<ob::SE2StateSpace> start(si), goal(si);
      to_state(w.queries[i].start, start);
      to_state(w.queries[i].goal, goal);
      pdef->clearSolutionPaths();
      prm.clearQuery();
      pdef->setStartAndGoalStates(start, goal);
      const Stopwatch watch;
      const double c0 = CpuMs();
      const ob::PlannerStatus status = prm.solve(ob::timedPlannerTerminationCondition(kOmplSeconds));
      cpu_ms.push_back(CpuMs() - c0);
      const double t = watch.Milliseconds();
      ms.push_back(t);
      if (status == ob::PlannerStatus::EXACT_SOLUTION) ++exact;
      if (!w.optimum[i].found) unreachable_ms.push_back(t);
    }
  }
  SetLatencyCounters(state, ms, cpu_ms);
  state.counters["exact"] = exact;
  state.counters["unreachable_p50_ms"] = Percentile(unreachable_ms, 0.5);
  state.counters["rss_growth_mb"] = RssMb() - rss0;
  state.counters["milestones_added"] = static_cast<double>(prm.milestoneCount() - milestones0);
  state.counters["milestones"] = static_cast<double>(milestones0);
  state.counters["build_s"] = build_s;
}
BENCHMARK(BM_OmplPrmSolve)->Iterations(1)->Unit(benchmark::kMillisecond);

// The grid with a 2 x 2 m block centred on the middle of the longest reachable A* path
// (a corridor on this floor), and the block's region.
std::pair<NavigationGrid, Region> BlockedGrid(const World& w) {
  size_t longest = 0;
  for (size_t i = 0; i < w.optimum.size(); ++i) {
    if (w.optimum[i].found && w.optimum[i].length > w.optimum[longest].length) longest = i;
  }
  const auto& path = w.optimum[longest].path;
  const Eigen::Vector2d c = path[path.size() / 2];
  const Region block{c.array() - 1.0, c.array() + 1.0};
  std::vector<uint8_t> free = w.nav.free;
  for (int row = 0; row < w.nav.grid.height; ++row) {
    for (int col = 0; col < w.nav.grid.width; ++col) {
      const Eigen::Vector2d p = w.nav.grid.CenterOf(col, row);
      if ((p.array() >= block.first.array()).all() && (p.array() <= block.second.array()).all()) {
        free[w.nav.grid.Index(col, row)] = 0;
      }
    }
  }
  return {MakeNavigationGrid(w.nav.grid, std::move(free)), block};
}

void BM_Repair(benchmark::State& state) {
  World& w = TheWorld();
  const auto [blocked, block] = BlockedGrid(w);
  std::unique_ptr<Roadmap> repaired;
  for (auto _ : state) {
    auto r = w.roadmap->Repaired(blocked, nullptr, {block});
    if (!r.ok()) std::abort();
    repaired = std::move(r).value();
  }
  // Quality on the changed floor, against A* on it (the first 200 queries).
  const GridAStar astar(repaired->grid(), repaired->options());
  int missed = 0, over = 0;
  for (int i = 0; i < 200; ++i) {
    const GridAStarResult best = astar.Plan(w.queries[i].start, w.queries[i].goal);
    const PlannedPath path = repaired->Plan(w.queries[i].start, w.queries[i].goal, Clock::now() + std::chrono::seconds(1));
    if (best.found && path.status != PlanStatus::kOk) ++missed;
    if (best.found && path.status == PlanStatus::kOk && path.length > 1.05 * best.length) ++over;
  }
  state.counters["repair_ms"] = repaired->stats().build_seconds * 1000;
  state.counters["bridges"] = static_cast<double>(repaired->stats().bridges);
  state.counters["kept_milestones"] = static_cast<double>(repaired->stats().kept_milestones);
  state.counters["milestones"] = static_cast<double>(repaired->stats().milestones);
  state.counters["missed_vs_astar"] = missed;
  state.counters["len_over_5pct"] = over;
}
BENCHMARK(BM_Repair)->Iterations(5)->Unit(benchmark::kMillisecond);

void BM_Rebuild(benchmark::State& state) {
  World& w = TheWorld();
  const auto [blocked, block] = BlockedGrid(w);
  for (auto _ : state) {
    auto r = Roadmap::Build(blocked, nullptr, WillowOptions());
    if (!r.ok()) std::abort();
    state.counters["rebuild_ms"] = (*r)->stats().build_seconds * 1000;
  }
}
BENCHMARK(BM_Rebuild)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace exomap::core::planning

BENCHMARK_MAIN();
