// exomap-sim-import: turns real buildings into simulator world files (docs/simulator.md).
//   exomap-sim-import occupancy --pgm MAP.pgm [--resolution 0.05] [--origin X Y]
//       [--ceiling 2.5] [--occupied 0.65] [--min-speck N] [--labels L.yaml] --out WORLD.yaml [--png TOP.png]
//   exomap-sim-import sdf --sdf FILE.world [--labels L.yaml] [--ceiling 2.5]
//       --out WORLD.yaml [--png TOP.png]

#include <CLI/CLI.hpp>

#include <iostream>

#include "sim/import/occupancy_import.h"
#include "sim/import/sdf_import.h"
#include "sim/import/top_view.h"
#include "sim/world.h"

namespace {

using namespace exomap;

int Fail(const core::Status& s) {
  std::cerr << "exomap-sim-import: " << s.ToString() << "\n";
  return 2;
}

// Validates, writes the world and optionally its top view.
int Finish(const sim::World& world, const std::string& out, const std::string& png) {
  core::Status s = sim::ValidateWorld(world);
  if (!s.ok()) return Fail(s);
  s = sim::WriteWorldYaml(world, out);
  if (!s.ok()) return Fail(s);
  std::cout << "wrote " << out << "\n";
  if (!png.empty()) {
    sim::TopViewOptions tv;
    tv.title = world.name;
    s = sim::WriteTopViewPng(world, {}, tv, png);
    if (!s.ok()) return Fail(s);
    std::cout << "wrote " << png << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"exomap-sim-import: occupancy maps and SDF worlds to simulator world files"};
  app.require_subcommand(1);
  std::string input, labels, out, png;
  sim::OccupancyImportOptions occ;
  std::vector<double> origin;
  sim::SdfImportOptions sdf;

  auto* oc = app.add_subcommand("occupancy", "PGM occupancy map -> world");
  oc->add_option("--pgm", input, "grey occupancy image: a PGM (P5/P2) or PNG")->required();
  oc->add_option("--resolution", occ.resolution, "metres per cell");
  oc->add_option("--origin", origin, "world x y of the lower-left corner")->expected(2);
  oc->add_option("--ceiling", occ.ceiling_z, "wall and ceiling height, metres");
  oc->add_option("--occupied", occ.occupied_threshold, "occupancy above which a cell is a wall");
  oc->add_option("--min-speck", occ.min_component_cells, "drop occupied specks below N cells");
  oc->add_option("--labels", labels, "place labels YAML");
  oc->add_option("--out", out, "world YAML to write")->required();
  oc->add_option("--png", png, "top-view PNG to write");

  auto* sd = app.add_subcommand("sdf", "SDF world or model of boxes -> world");
  sd->add_option("--sdf", input, "SDF .world or model.sdf")->required();
  sd->add_option("--labels", labels, "place labels YAML");
  sd->add_option("--ceiling", sdf.ceiling_z, "ceiling height, metres");
  sd->add_option("--out", out, "world YAML to write")->required();
  sd->add_option("--png", png, "top-view PNG to write");

  CLI11_PARSE(app, argc, argv);
  try {
    if (oc->parsed()) {
      if (origin.size() == 2) occ.origin = {origin[0], origin[1]};
      occ.labels = labels;
      occ.name = std::filesystem::path(input).stem().string();
      auto r = sim::ImportOccupancyMap(input, occ);
      if (!r.ok()) return Fail(r.status());
      std::cout << r->width << " x " << r->height << " cells, " << r->occupied_cells
                << " occupied (" << r->dropped_cells << " dropped as specks) -> " << r->rectangles
                << " walls\n";
      return Finish(r->world, out, png);
    }
    sdf.labels = labels;
    auto r = sim::ImportSdfWorld(input, sdf);
    if (!r.ok()) return Fail(r.status());
    std::cout << r->walls << " walls, " << r->objects << " objects, " << r->tilted
              << " tilted boxes as bounding boxes, " << r->skipped.size() << " skipped:\n";
    for (const auto& s : r->skipped) std::cout << "  " << s << "\n";
    return Finish(r->world, out, png);
  } catch (const std::exception& e) {
    std::cerr << "exomap-sim-import: internal error: " << e.what() << "\n";
    return 1;
  }
}
