// exomap-sim: simulated exoskeleton sessions with ground truth (docs/simulator.md).
//   exomap-sim scenario NAME --out DIR [--seed N] [--scenarios DIR]
//   exomap-sim walk --world W --walk P [--changes C] --seed N --out DIR
//   exomap-sim render-map --world W [--walk P] [--changes C] --out PNG

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>

#include "sim/changes.h"
#include "sim/euroc_scenario.h"
#include "sim/import/top_view.h"
#include "sim/scenario.h"
#include "sim/scenario_catalog.h"
#include "sim/sim_usage.h"

namespace {

using namespace exomap;
namespace fs = std::filesystem;

// Reports a failed command on stderr; returns 2 for a bad or missing input, else 1.
int Fail(const core::Status& s) {
  std::cerr << "exomap-sim: " << s.ToString() << "\n";
  return s.code() == core::StatusCode::kInvalidArgument || s.code() == core::StatusCode::kNotFound
             ? 2
             : 1;
}

// The world of `world_path` with the changes of `changes_path` (if any) applied; `before`
// receives the world without them.
core::StatusOr<sim::World> WorldWithChanges(const std::string& world_path,
                                            const std::string& changes_path, sim::World* before) {
  auto world = sim::LoadWorldYaml(world_path);
  if (!world.ok()) return world.status();
  *before = *world;
  if (changes_path.empty()) return world;
  auto changes = sim::LoadChangesYaml(changes_path);
  if (!changes.ok()) return changes.status();
  return sim::ApplyChanges(*world, *changes);
}

// `exomap-sim scenario euroc`: the six EuRoC flights of `scenarios`/euroc on the real data.
int RunEurocCmd(const fs::path& scenarios, const std::string& data, const std::string& out,
                uint64_t seed) {
  sim::EurocRunOptions o;
  o.scenario_dir = scenarios / "euroc";
  o.data_dir = data;
  o.seed = seed;
  auto run = sim::RunEurocScenario(o, out);
  if (!run.ok()) return Fail(run.status());
  for (size_t i = 0; i < run->sessions.size(); ++i) {
    const auto& r = run->sessions[i];
    std::cout << run->dirs[i].string() << ": " << r.session.header.vertices.size()
              << " vertices, " << r.path_length << " m, " << r.loop_edges << " loop edges ("
              << r.wrong_loop_edges << " wrong), render " << r.render_seconds << " s\n";
  }
  std::cout << "wrote " << (std::filesystem::path(out) / "scenario.json").string() << "\n";
  return 0;
}

// "human, exo, planning-demo (in DIR)": the scenarios `where` holds, or why none were found.
std::string ScenarioListing(const core::StatusOr<fs::path>& where) {
  if (!where.ok()) return where.status().message();
  std::string names;
  for (const std::string& name : sim::ListScenarios(*where)) {
    names += (names.empty() ? "" : ", ") + name;
  }
  return (names.empty() ? "none" : names) + " (in " + where->string() + ")";
}

// `exomap-sim scenario NAME`: NAME is a folder holding scenario.yaml, or a scenario of the
// scenarios folder (the --scenarios flag, else the one found next to the binary).
int RunScenarioCmd(const std::string& name, const std::string& scenarios_flag,
                   const fs::path& executable, const std::string& out, uint64_t seed,
                   const std::string& data) {
  fs::path dir = name;
  if (!fs::exists(dir / "scenario.yaml")) {
    const auto where = sim::FindScenarioDir(scenarios_flag, executable);
    if (!where.ok()) return sim::UsageError(where.status().message());
    const std::vector<std::string> known = sim::ListScenarios(*where);
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      return sim::UsageError("no scenario '" + name + "'; the scenarios are: " +
                             ScenarioListing(where) + " (see `exomap-sim scenario --help`)");
    }
    if (name == "euroc") return RunEurocCmd(*where, data, out, seed);
    dir = *where / name;
  }
  auto spec = sim::LoadScenario(dir);
  if (!spec.ok()) return Fail(spec.status());
  auto run = sim::RunScenario(*spec, seed, out);
  if (!run.ok()) return Fail(run.status());
  for (size_t i = 0; i < run->sessions.size(); ++i) {
    const auto& r = run->sessions[i];
    std::cout << run->dirs[i].string() << ": " << r.session.header.vertices.size() << " vertices, "
              << r.path_length << " m, " << r.loop_edges << " loop edges (" << r.wrong_loop_edges
              << " wrong), render " << r.render_seconds << " s\n";
  }
  std::cout << "wrote " << (std::filesystem::path(out) / "scenario.json").string() << "\n";
  return 0;
}

// `exomap-sim walk`: one walk in a world, written as a bundle with ground truth.
int RunWalkCmd(const std::string& world_path, const std::string& walk_path,
               const std::string& changes_path, uint64_t seed, const std::string& out,
               const std::string& name, int width, int height, bool stereo) {
  sim::World before;
  auto during = WorldWithChanges(world_path, changes_path, &before);
  if (!during.ok()) return Fail(during.status());
  auto walk = sim::LoadWalkYaml(walk_path);
  if (!walk.ok()) return Fail(walk.status());
  sim::WalkRunOptions opt;
  opt.session.camera = sim::DefaultThighCamera(width, height);
  opt.session.stereo = stereo;
  if (stereo) opt.session.camera.stereo_baseline = 0.11;
  opt.session.seed = seed;
  opt.session.name = name;
  opt.session.id = sim::DeterministicUuid("walk/" + world_path + "/" + walk_path + "/" +
                                          changes_path + "/" + std::to_string(seed));
  auto r = sim::RunWalk(before, *during, *walk, opt, out);
  if (!r.ok()) return Fail(r.status());
  std::cout << out << ": " << r->session.header.vertices.size() << " vertices, " << r->path_length
            << " m, " << r->loop_edges << " loop edges (" << r->wrong_loop_edges
            << " wrong), render " << r->render_seconds << " s\n";
  return 0;
}

// `exomap-sim render-map`: the world (and a walk) drawn from above as PNG.
int RunRenderMapCmd(const std::string& world_path, const std::string& walk_path,
                    const std::string& changes_path, const std::string& out) {
  sim::World before;
  auto world = WorldWithChanges(world_path, changes_path, &before);
  if (!world.ok()) return Fail(world.status());
  std::vector<sim::TopViewPath> paths;
  if (!walk_path.empty()) {
    auto walk = sim::LoadWalkYaml(walk_path);
    if (!walk.ok()) return Fail(walk.status());
    auto traj = sim::MakeBaseTrajectory(*world, *walk, {}, {});
    if (!traj.ok()) return Fail(traj.status());
    sim::TopViewPath p;
    for (const auto& s : *traj) p.points.push_back(s.pose.translation.head<2>());
    p.markers = walk->waypoints;
    paths.push_back(p);
  }
  sim::TopViewOptions tv;
  tv.title = world->name;
  const core::Status s = sim::WriteTopViewPng(*world, paths, tv, out);
  if (!s.ok()) return Fail(s);
  std::cout << "wrote " << out << "\n";
  return 0;
}

// The value of --scenarios on the command line ("" when absent), read before parsing so that
// --help can list the scenarios of that folder.
std::string ScenariosFlag(int argc, char** argv) {
  const std::string flag = "--scenarios";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == flag && i + 1 < argc) return argv[i + 1];
    if (arg.rfind(flag + "=", 0) == 0) return arg.substr(flag.size() + 1);
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path executable = sim::ExecutablePath(argv[0]);
  const std::string listing =
      ScenarioListing(sim::FindScenarioDir(ScenariosFlag(argc, argv), executable));
  CLI::App app{"exomap-sim: simulated exoskeleton sessions with ground truth"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "exomap-sim " EXOMAP_VERSION);
  app.footer("Scenarios: " + listing);
  std::string name, out, scenarios, world, walk, changes;
  std::string session_name = "sim walk";
  std::string data = EXOMAP_DATA_DIR;  // the real-data folder the build was configured with
  uint64_t seed = 1;
  int width = 640, height = 480;
  bool stereo = false;

  auto* sc = app.add_subcommand("scenario", "run a scenario: " + listing);
  sc->add_option("name", name, "a scenario of the scenarios folder, or a folder with scenario.yaml")
      ->required();
  sc->add_option("--out", out, "output directory")->required();
  sc->add_option("--seed", seed, "random seed");
  sc->add_option("--scenarios", scenarios,
                 "folder holding the scenario folders (default: scenarios/ next to exomap-sim, "
                 "else ../share/exomap/scenarios from it)");
  sc->add_option("--data", data, "euroc: folder with euroc_groundtruth/ and euroc_estimates/")
      ->capture_default_str();

  auto* wk = app.add_subcommand("walk", "simulate one walk in a world");
  wk->add_option("--world", world, "world YAML")->required();
  wk->add_option("--walk", walk, "walk YAML")->required();
  wk->add_option("--changes", changes, "change list YAML applied before the walk");
  wk->add_option("--seed", seed, "random seed")->required();
  wk->add_option("--out", out, "bundle directory")->required();
  wk->add_option("--name", session_name, "session name");
  wk->add_option("--width", width, "image width");
  wk->add_option("--height", height, "image height");
  wk->add_flag("--stereo", stereo, "also render right images (11 cm baseline)");

  auto* rm = app.add_subcommand("render-map", "draw a world (and a walk) from above as PNG");
  rm->add_option("--world", world, "world YAML")->required();
  rm->add_option("--walk", walk, "walk YAML to draw");
  rm->add_option("--changes", changes, "change list YAML applied first");
  rm->add_option("--out", out, "PNG file")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return sim::ExitOnParseError(app, e);
  }
  try {
    if (sc->parsed()) return RunScenarioCmd(name, scenarios, executable, out, seed, data);
    if (wk->parsed()) {
      return RunWalkCmd(world, walk, changes, seed, out, session_name, width, height, stereo);
    }
    return RunRenderMapCmd(world, walk, changes, out);
  } catch (const std::exception& e) {
    std::cerr << "exomap-sim: internal error: " << e.what() << "\n";
    return 1;
  }
}
