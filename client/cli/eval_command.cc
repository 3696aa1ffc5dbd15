#include "client/cli/eval_command.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "client/cli/cli_checks.h"
#include "core/change/change_detection.h"
#include "core/eval/change_metrics.h"
#include "core/eval/map_metrics.h"
#include "core/eval/trajectory_metrics.h"
#include "core/io/ply.h"
#include "core/io/tum.h"

namespace exomap::client {
namespace {

int Fail(const core::Status& status, std::ostream& err) {
  err << "exomap: " << status.ToString() << "\n";
  return 1;
}

core::StatusOr<core::TrajectoryEvalOptions> ToOptions(const EvalTrajectoryArgs& args) {
  core::TrajectoryEvalOptions options;
  options.max_dt = args.max_dt;
  options.segment_length = args.segment;
  options.association =
      args.interpolate ? core::AssociationMethod::kInterpolate : core::AssociationMethod::kNearest;
  if (args.align == "se3") {
    options.alignment = core::AlignmentKind::kSe3;
  } else if (args.align == "sim3") {
    options.alignment = core::AlignmentKind::kSim3;
  } else if (args.align == "none") {
    options.alignment = core::AlignmentKind::kNone;
  } else {
    return core::InvalidArgument("--align must be se3, sim3 or none, got '" + args.align + "'");
  }
  EXOMAP_RETURN_IF_ERROR(options.Validate());
  return options;
}

core::StatusOr<std::vector<core::TrajectoryPair>> ReadPairs(const EvalTrajectoryArgs& args) {
  if (args.est.empty() || args.est.size() != args.gt.size()) {
    return core::InvalidArgument("give one --gt per --est (got " + std::to_string(args.est.size()) +
                                 " --est and " + std::to_string(args.gt.size()) + " --gt)");
  }
  std::vector<core::TrajectoryPair> pairs(args.est.size());
  for (size_t k = 0; k < args.est.size(); ++k) {
    auto est = core::ReadTum(args.est[k]);
    if (!est.ok()) return est.status();
    auto gt = core::ReadTum(args.gt[k]);
    if (!gt.ok()) return gt.status();
    pairs[k] = {std::move(*est), std::move(*gt)};
  }
  return pairs;
}

nlohmann::json MetricsJson(const core::TrajectoryMetrics& m) {
  return {{"pairs", m.matched_pairs},
          {"unmatched", m.unmatched_estimates},
          {"ate_rmse", m.ate.rmse},
          {"ate_mean", m.ate.mean},
          {"ate_median", m.ate.median},
          {"ate_max", m.ate.max},
          {"ate_rot_rmse_deg", m.ate_rotation_deg.rmse},
          {"rpe_rmse", m.rpe.rmse},
          {"rpe_mean", m.rpe.mean},
          {"rpe_segments", m.rpe.count},
          {"gt_path_length", m.ground_truth_path_length}};
}

nlohmann::json ResultJson(const core::TrajectoryEvalResult& r, const EvalTrajectoryArgs& args) {
  nlohmann::json j = MetricsJson(r.overall);
  const Eigen::Vector3d t = r.alignment.T_gt_est.translation();
  const Eigen::Quaterniond q(r.alignment.T_gt_est.linear());
  j["segment_length"] = args.segment;
  j["max_dt"] = args.max_dt;
  j["association"] = args.interpolate ? "interpolate" : "nearest";
  j["alignment"] = {{"kind", args.align},
                    {"scale", r.alignment.scale},
                    {"translation", {t.x(), t.y(), t.z()}},
                    {"rotation_xyzw", {q.x(), q.y(), q.z(), q.w()}},
                    {"degenerate", r.alignment.degenerate}};
  nlohmann::json sessions = nlohmann::json::array();
  for (size_t k = 0; k < r.sessions.size(); ++k) {
    nlohmann::json s = MetricsJson(r.sessions[k]);
    s["est"] = args.est[k];
    s["gt"] = args.gt[k];
    sessions.push_back(s);
  }
  j["sessions"] = sessions;
  return j;
}

// "0.0545" or "n/a" when there is no value (e.g. a trajectory shorter than one segment).
std::string Metres(double v) {
  if (std::isnan(v)) return "n/a";
  std::ostringstream out;
  out << std::fixed << std::setprecision(4) << v;
  return out.str();
}

void PrintMetrics(const core::TrajectoryMetrics& m, double segment, std::ostream& out) {
  out << "  pairs " << m.matched_pairs << " (" << m.unmatched_estimates
      << " estimate poses without ground truth), ground-truth path "
      << Metres(m.ground_truth_path_length) << " m\n"
      << "  ATE [m]  rmse " << Metres(m.ate.rmse) << "  mean " << Metres(m.ate.mean) << "  median "
      << Metres(m.ate.median) << "  max " << Metres(m.ate.max) << "  (rotation rmse "
      << Metres(m.ate_rotation_deg.rmse) << " deg)\n"
      << "  RPE " << segment << " m [m]  rmse " << Metres(m.rpe.rmse) << "  mean "
      << Metres(m.rpe.mean) << "  over " << m.rpe.count << " segments\n";
}

void PrintText(const core::TrajectoryEvalResult& r, const EvalTrajectoryArgs& args,
               std::ostream& out) {
  const Eigen::AngleAxisd aa(r.alignment.T_gt_est.linear());
  out << "alignment " << args.align << ": rotation " << Metres(aa.angle() * 180 / M_PI)
      << " deg, translation " << r.alignment.T_gt_est.translation().norm() << " m, scale "
      << r.alignment.scale << (r.alignment.degenerate ? " (degenerate: collinear path)" : "")
      << "\n";
  if (r.sessions.size() > 1) {
    for (size_t k = 0; k < r.sessions.size(); ++k) {
      out << "session " << k << ": " << args.est[k] << " vs " << args.gt[k] << "\n";
      PrintMetrics(r.sessions[k], args.segment, out);
    }
    out << "all sessions:\n";
  }
  PrintMetrics(r.overall, args.segment, out);
}

// ---- eval changes / eval map ----

nlohmann::json ScoresJson(const core::ChangeScores& s) {
  return {{"precision", s.precision},
          {"recall", s.recall},
          {"f_score", s.f_score},
          {"chamfer", std::isnan(s.chamfer) ? nlohmann::json() : nlohmann::json(s.chamfer)},
          {"detected", s.detected},
          {"outside_region", s.outside_region},
          {"true_positives", s.true_positives},
          {"ground_truth", s.ground_truth},
          {"recalled", s.recalled},
          {"coverage", s.coverage},
          {"false_negatives", s.false_negatives}};
}

std::string Percent(double v) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << 100 * v << " %";
  return out.str();
}

void PrintScores(const char* name, const core::ChangeScores& s, std::ostream& out) {
  out << "  " << std::left << std::setw(8) << name << " precision " << Percent(s.precision)
      << "  recall " << Percent(s.recall) << "  F " << Percent(s.f_score) << "  Chamfer "
      << Metres(s.chamfer) << " m  (" << s.detected << " detected in region, " << s.outside_region
      << " outside; " << s.ground_truth << " ground-truth points, " << Percent(s.coverage)
      << " of them within reach of a detection)\n";
}

// Points of a PLY file; errors name the file.
core::StatusOr<std::vector<Eigen::Vector3f>> ReadPoints(const std::filesystem::path& path) {
  auto cloud = core::ReadPly(path);
  if (!cloud.ok()) return cloud.status();
  return std::move(cloud->points);
}

// Map points: a .ply's points, or the occupied voxel centres of a .ot/.bt octree.
core::StatusOr<std::vector<Eigen::Vector3f>> ReadMapPoints(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext != ".ot" && ext != ".bt") return ReadPoints(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::NotFound("cannot open " + path.string());
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto tree = core::change::DeserializeOctree(bytes);
  if (!tree.ok()) return core::InvalidArgument(path.string() + ": " + tree.status().message());
  return core::change::OccupiedVoxelCenters(**tree);
}

// The map points classified as unchanged, from dir/before.ply and dir/after.ply (written by
// `exomap changes --with-maps`); nullopt when the directory has neither.
core::StatusOr<std::optional<core::UnchangedPoints>> ReadUnchanged(
    const std::filesystem::path& dir, const std::vector<Eigen::Vector3f>& added,
    const std::vector<Eigen::Vector3f>& removed) {
  const bool has_before = std::filesystem::exists(dir / "before.ply");
  const bool has_after = std::filesystem::exists(dir / "after.ply");
  if (!has_before && !has_after) return std::optional<core::UnchangedPoints>();
  if (!has_before || !has_after)
    return core::NotFound(dir.string() + " holds only one of before.ply and after.ply");
  auto before = ReadPoints(dir / "before.ply");
  if (!before.ok()) return before.status();
  auto after = ReadPoints(dir / "after.ply");
  if (!after.ok()) return after.status();
  return std::optional<core::UnchangedPoints>(
      core::UnchangedPoints{core::PointsNotIn(*before, removed), core::PointsNotIn(*after, added)});
}

}  // namespace

int RunEvalChanges(const EvalChangesArgs& args, std::ostream& out, std::ostream& err) {
  const std::filesystem::path dir(args.detected);
  auto added = ReadPoints(dir / "added.ply");
  if (!added.ok()) return Fail(added.status(), err);
  auto removed = ReadPoints(dir / "removed.ply");
  if (!removed.ok()) return Fail(removed.status(), err);
  auto gt = core::ReadPly(args.gt);
  if (!gt.ok()) return Fail(gt.status(), err);
  if (args.reverse) {
    for (auto& label : gt->labels) {
      if (label == core::kGroundTruthAdded || label == core::kGroundTruthRemoved)
        label = core::kGroundTruthAdded + core::kGroundTruthRemoved - label;
    }
  }
  core::ChangeEvalOptions options{.threshold = args.threshold, .region_margin = args.region_margin};
  auto unchanged = ReadUnchanged(dir, *added, *removed);
  if (!unchanged.ok()) return Fail(unchanged.status(), err);
  auto r = core::EvaluateChanges(*added, *removed, gt->points, gt->labels, options,
                                 unchanged->has_value() ? &**unchanged : nullptr);
  if (!r.ok()) return Fail(r.status(), err);
  if (args.json) {
    out << nlohmann::json{{"threshold", args.threshold},
                          {"region_margin", args.region_margin},
                          {"recall_over_map_points", r->recall_over_map_points},
                          {"all", ScoresJson(r->all)},
                          {"added", ScoresJson(r->added)},
                          {"removed", ScoresJson(r->removed)}}
               .dump(2)
        << "\n";
    return 0;
  }
  out << "change detection, threshold " << args.threshold << " m, region " << args.region_margin
      << " m around ground-truth changes:\n";
  out << (r->recall_over_map_points
              ? "  recall over the map's points (before.ply, after.ply): unobserved changes "
                "are neither found nor missed\n"
              : "  no before.ply/after.ply: recall counts every ground-truth point, observed "
                "or not (`exomap changes --with-maps` writes them)\n");
  PrintScores("all", r->all, out);
  PrintScores("added", r->added, out);
  PrintScores("removed", r->removed, out);
  return 0;
}

int RunEvalMap(const EvalMapArgs& args, std::ostream& out, std::ostream& err) {
  auto map = ReadMapPoints(args.map);
  if (!map.ok()) return Fail(map.status(), err);
  auto gt = ReadPoints(args.gt);
  if (!gt.ok()) return Fail(gt.status(), err);
  auto q = core::EvaluateMap(*map, *gt);
  if (!q.ok()) return Fail(q.status(), err);
  if (args.json) {
    out << nlohmann::json{{"points", q->points},
                          {"outside_ground_truth", q->outside_ground_truth},
                          {"mean", q->mean},
                          {"median", q->median},
                          {"max", q->max},
                          {"p90", q->p90}}
               .dump(2)
        << "\n";
  } else {
    out << "point-to-point distance over " << q->points << " map points [m]: mean "
        << Metres(q->mean) << "  median " << Metres(q->median) << "  max " << Metres(q->max)
        << "  90% " << Metres(q->p90) << "\n";
    if (q->outside_ground_truth > 0) {
      out << "(" << q->outside_ground_truth
          << " map points beyond the ground truth's extent were left out)\n";
    }
  }
  return 0;
}

namespace {

void AddEvalChanges(CLI::App* eval, std::function<int()>* action) {
  auto args = std::make_shared<EvalChangesArgs>();
  auto* cmd = eval->add_subcommand(
      "changes", "Precision, recall, F-score and Chamfer of detected changes (paper Table II)");
  cmd->add_option("--detected", args->detected, "directory holding added.ply and removed.ply")
      ->required();
  cmd->add_option("--gt", args->gt, "labelled changes.ply (1 = added, 2 = removed)")->required();
  cmd->add_flag("--json", args->json, "print the result as JSON");
  cmd->add_option("--threshold", args->threshold, "association distance, m")->capture_default_str();
  cmd->add_option("--region-margin", args->region_margin,
                  "score only detections within this distance of a ground-truth change, m")
      ->capture_default_str();
  cmd->add_flag("--reverse", args->reverse,
                "the detection ran from the changed world back to the earlier one: swap the "
                "ground truth's added and removed labels");
  cmd->callback(
      [args, action] { *action = [args] { return RunEvalChanges(*args, std::cout, std::cerr); }; });
}

void AddEvalMap(CLI::App* eval, std::function<int()>* action) {
  auto args = std::make_shared<EvalMapArgs>();
  auto* cmd = eval->add_subcommand(
      "map", "Point-to-point distance of a map to a ground-truth scan (paper Table III)");
  cmd->add_option("--map", args->map, "map points: .ply, or a .ot/.bt octree")->required();
  cmd->add_option("--gt", args->gt, "ground-truth scan .ply")->required();
  cmd->add_flag("--json", args->json, "print the result as JSON");
  cmd->callback(
      [args, action] { *action = [args] { return RunEvalMap(*args, std::cout, std::cerr); }; });
}

}  // namespace

int RunEvalTrajectory(const EvalTrajectoryArgs& args, std::ostream& out, std::ostream& err) {
  auto options = ToOptions(args);
  if (!options.ok()) return Fail(options.status(), err);
  auto pairs = ReadPairs(args);
  if (!pairs.ok()) return Fail(pairs.status(), err);
  auto result = core::EvaluateTrajectories(*pairs, *options);
  if (!result.ok()) return Fail(result.status(), err);
  if (args.json) {
    out << ResultJson(*result, args).dump(2) << "\n";
  } else {
    PrintText(*result, args, out);
  }
  return 0;
}

void AddEvalCommands(CLI::App& app, std::function<int()>* action) {
  auto args = std::make_shared<EvalTrajectoryArgs>();
  auto* eval = app.add_subcommand("eval", "Evaluate results locally against ground truth");
  eval->require_subcommand(1);
  auto* traj = eval->add_subcommand(
      "trajectory",
      "ATE (after one joint alignment) and RPE of TUM estimates vs ground truth. Poses are "
      "matched by time; `exomap export poses` writes the keyframe index as the time of a "
      "session without timestamps, so two exports of one session match each other");
  traj->add_option("--est", args->est, "estimate TUM file (repeat for several sessions)")
      ->required();
  traj->add_option("--gt", args->gt, "ground-truth TUM file, one per --est")->required();
  traj->add_flag("--json", args->json, "print the result as JSON");
  traj->add_option("--max-dt", args->max_dt, "max time difference for matching, s")
      ->check(PositiveNumber("seconds"))
      ->capture_default_str();
  traj->add_option("--segment", args->segment, "RPE segment length of ground-truth path, m")
      ->check(PositiveNumber("metres"))
      ->capture_default_str();
  traj->add_option("--align", args->align, "alignment: se3, sim3 or none")
      ->check(CLI::IsMember({"se3", "sim3", "none"}))
      ->capture_default_str();
  traj->add_flag("--interpolate", args->interpolate,
                 "interpolate ground truth at estimate times instead of nearest matching");
  traj->callback([args, action] {
    *action = [args] { return RunEvalTrajectory(*args, std::cout, std::cerr); };
  });
  AddEvalChanges(eval, action);
  AddEvalMap(eval, action);
}

}  // namespace exomap::client
