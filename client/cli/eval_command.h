#pragma once
// The `exomap eval` subcommands, computed locally (no server needed): `trajectory` (ATE and
// RPE from TUM files), `changes` (paper Table II) and `map` (paper Table III).

#include <CLI/CLI.hpp>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace exomap::client {

// Arguments of `eval trajectory`; est[i] is evaluated against gt[i], all aligned jointly.
struct EvalTrajectoryArgs {
  std::vector<std::string> est;
  std::vector<std::string> gt;
  bool json = false;
  double max_dt = 0.02;       // s
  double segment = 1.0;       // m
  std::string align = "se3";  // se3, sim3 or none
  bool interpolate = false;   // interpolate ground truth instead of nearest matching
};

// Runs the evaluation: the report goes to `out`, errors to `err` as "exomap: <code>: <msg>".
// Returns the process exit status (0 ok, 1 error).
int RunEvalTrajectory(const EvalTrajectoryArgs& args, std::ostream& out, std::ostream& err);

// Arguments of `eval changes`: DIR/added.ply and DIR/removed.ply against a labelled
// changes.ply (1 = added, 2 = removed), all in one frame.
struct EvalChangesArgs {
  std::string detected;  // directory with added.ply and removed.ply
  std::string gt;        // changes.ply
  bool json = false;
  double threshold = 0.05;     // m, association distance (paper: 5 cm)
  double region_margin = 0.3;  // m around ground-truth changes that is scored
  bool reverse = false;        // detection ran from the later to the earlier world: swap labels
};

// Runs `eval changes` (precision, recall, F-score, Chamfer); returns the exit status.
int RunEvalChanges(const EvalChangesArgs& args, std::ostream& out, std::ostream& err);

// Arguments of `eval map`: a map (.ply points, or a .ot/.bt octree's occupied voxel
// centres) against a ground-truth scan (.ply), in one frame.
struct EvalMapArgs {
  std::string map;
  std::string gt;
  bool json = false;
};

// Runs `eval map` (point-to-point distance mean, median, max, 90th percentile).
int RunEvalMap(const EvalMapArgs& args, std::ostream& out, std::ostream& err);

// Registers `eval trajectory`, `eval changes` and `eval map` on `app`; when that subcommand is
// parsed, *action is set to a function that runs it and returns the exit status.
void AddEvalCommands(CLI::App& app, std::function<int()>* action);

}  // namespace exomap::client
