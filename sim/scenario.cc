#include "sim/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "client/bundle/bundle.h"
#include "sim/changes.h"
#include "sim/renderer.h"

namespace exomap::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Vector3d ReadQueryPose(const YAML::Node& n) {
  return {n[0].as<double>(), n[1].as<double>(), n[2].as<double>() * kDeg};
}

// A world pose (x, y, yaw) expressed in a map frame with world_T_map.
nlohmann::json ToMap(const Eigen::Isometry3d& world_T_map, const Eigen::Vector3d& q) {
  const Eigen::Isometry3d map_T_world = world_T_map.inverse();
  const Eigen::Vector3d p = map_T_world * Eigen::Vector3d(q.x(), q.y(), 0);
  const Eigen::Vector3d dir =
      map_T_world.linear() * Eigen::Vector3d(std::cos(q.z()), std::sin(q.z()), 0);
  return nlohmann::json::array({p.x(), p.y(), std::atan2(dir.y(), dir.x())});
}

}  // namespace

core::StatusOr<ScenarioSpec> LoadScenario(const std::filesystem::path& dir) {
  const auto file = dir / "scenario.yaml";
  if (!std::filesystem::exists(file)) return core::NotFound("no scenario file " + file.string());
  ScenarioSpec s;
  s.name = dir.filename().string();
  try {
    const YAML::Node n = YAML::LoadFile(file.string());
    if (!n["world"]) return core::InvalidArgument(file.string() + ": missing 'world'");
    s.world = dir / n["world"].as<std::string>();
    for (const auto& e : n["sessions"]) {
      ScenarioSession ss;
      ss.name = e["name"].as<std::string>();
      ss.walk = dir / e["walk"].as<std::string>();
      if (e["changes"]) ss.changes = dir / e["changes"].as<std::string>();
      if (e["day"]) ss.day = e["day"].as<int>();
      if (e["area"]) ss.area = e["area"].as<int>();
      s.sessions.push_back(ss);
    }
    if (const auto q = n["query"]) {
      s.query_start = ReadQueryPose(q["start"]);
      s.query_goal = ReadQueryPose(q["goal"]);
    }
    if (const auto o = n["options"]) {
      if (o["width"]) s.width = o["width"].as<int>();
      if (o["height"]) s.height = o["height"].as<int>();
      if (o["keyframe_distance"]) s.keyframe_distance = o["keyframe_distance"].as<double>();
      if (o["stereo"]) s.stereo = o["stereo"].as<bool>();
      if (o["ground_truth_spacing"]) {
        s.ground_truth_spacing = o["ground_truth_spacing"].as<double>();
      }
    }
  } catch (const YAML::Exception& e) {
    return core::InvalidArgument(file.string() + ": " + e.what());
  }
  if (s.sessions.empty()) return core::InvalidArgument(file.string() + ": no sessions");
  return s;
}

core::StatusOr<SessionSimResult> RunWalk(const World& before, const World& during,
                                         const WalkSpec& walk, const WalkRunOptions& options,
                                         const std::filesystem::path& out) {
  auto base = MakeBaseTrajectory(during, walk, options.plan, options.gait);
  if (!base.ok()) return base.status();
  auto renderer = Renderer::Create(during);
  if (!renderer.ok()) return renderer.status();
  SessionSimOptions so = options.session;
  if (walk.keyframe_distance) so.keyframe_distance = *walk.keyframe_distance;
  if (walk.keyframe_angle_deg) so.keyframe_angle_deg = *walk.keyframe_angle_deg;
  if (!walk.trajectory.empty()) so.angle_from_heading = false;
  if (!walk.estimate.empty()) {
    auto est = core::ReadTum(walk.estimate);
    if (!est.ok()) return est.status();
    if (est->empty()) return core::InvalidArgument(walk.estimate.string() + ": no poses");
    so.odometry_source = std::move(*est);
  }
  auto result = SimulateSession(**renderer, during, *base, so);
  if (!result.ok()) return result.status();
  EXOMAP_RETURN_IF_ERROR(client::WriteBundle(result->session, out));
  EXOMAP_RETURN_IF_ERROR(WriteGroundTruth(out, *result, before, during, options.ground_truth));
  result->session.keyframes.clear();
  return result;
}

core::StatusOr<ScenarioRunResult> RunScenario(const ScenarioSpec& spec, uint64_t seed,
                                              const std::filesystem::path& out) {
  auto world = LoadWorldYaml(spec.world);
  if (!world.ok()) return world.status();
  World current = *world;
  ScenarioRunResult run;
  nlohmann::json sessions = nlohmann::json::array();
  for (size_t i = 0; i < spec.sessions.size(); ++i) {
    const ScenarioSession& ss = spec.sessions[i];
    World before = current;
    if (!ss.changes.empty()) {
      auto changes = LoadChangesYaml(ss.changes);
      if (!changes.ok()) return changes.status();
      auto changed = ApplyChanges(current, *changes);
      if (!changed.ok()) {
        return core::InvalidArgument(ss.changes.string() + ": " + changed.status().message());
      }
      current = *changed;
    }
    auto walk = LoadWalkYaml(ss.walk);
    if (!walk.ok()) return walk.status();
    WalkRunOptions opt;
    opt.session.camera = DefaultThighCamera(spec.width, spec.height);
    opt.session.stereo = spec.stereo;
    opt.ground_truth.spacing = spec.ground_truth_spacing;
    if (spec.stereo) opt.session.camera.stereo_baseline = 0.11;
    if (spec.keyframe_distance) opt.session.keyframe_distance = *spec.keyframe_distance;
    opt.session.seed = seed * 1000 + i;
    opt.session.name = spec.name + " " + ss.name;
    opt.session.id =
        DeterministicUuid(spec.name + "/" + std::to_string(seed) + "/" + std::to_string(i));
    opt.session.started_at_ms =
        1767225600000 + (ss.day - 1) * 86400000LL + static_cast<int64_t>(i) * 3600000LL;
    const auto dir = out / ss.name;
    auto r = RunWalk(before, current, *walk, opt, dir);
    if (!r.ok()) {
      return core::Status(r.status().code(), "session " + ss.name + ": " + r.status().message());
    }
    const Eigen::Quaterniond q(r->world_T_map.linear());
    const Eigen::Vector3d t = r->world_T_map.translation();
    sessions.push_back({{"dir", ss.name},
                        {"name", opt.session.name},
                        {"day", ss.day},
                        {"area", ss.area},
                        {"id", r->session.header.id},
                        {"world_T_map", {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}},
                        {"vertices", r->session.header.vertices.size()},
                        {"loop_edges", r->loop_edges},
                        {"wrong_loop_edges", r->wrong_loop_edges},
                        {"path_length_m", std::round(r->path_length * 1000) / 1000}});
    run.dirs.push_back(dir);
    run.sessions.push_back(std::move(*r));
  }
  nlohmann::json doc = {{"scenario", spec.name}, {"seed", seed}, {"sessions", sessions}};
  if (spec.query_start && spec.query_goal) {
    const auto& T = run.sessions.front().world_T_map;
    doc["query"] = {{"start", ToMap(T, *spec.query_start)}, {"goal", ToMap(T, *spec.query_goal)}};
  }
  std::ofstream f(out / "scenario.json", std::ios::trunc);
  if (!f) return core::NotFound("cannot write " + (out / "scenario.json").string());
  f << doc.dump(2) << "\n";
  return run;
}

}  // namespace exomap::sim
