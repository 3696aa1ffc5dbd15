#include "sim/euroc_scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "client/bundle/bundle.h"
#include "sim/changes.h"
#include "sim/ground_truth.h"
#include "sim/renderer.h"
#include "sim/session_sim.h"

namespace exomap::sim {
namespace {

namespace fs = std::filesystem;

bool Wanted(const EurocRunOptions& o, const std::string& name) {
  return o.only.empty() || std::find(o.only.begin(), o.only.end(), name) != o.only.end();
}

// The scenario.json entry of one finished session.
nlohmann::json SessionJson(const EurocSession& s, const SessionSimResult& r, const std::string& name) {
  const Eigen::Quaterniond q(r.world_T_map.linear());
  const Eigen::Vector3d t = r.world_T_map.translation();
  return {{"dir", s.name}, {"name", name}, {"day", s.day}, {"area", s.area},
          {"id", r.session.header.id},
          {"world_T_map", {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}},
          {"vertices", r.session.header.vertices.size()}, {"loop_edges", r.loop_edges},
          {"wrong_loop_edges", r.wrong_loop_edges},
          {"path_length_m", std::round(r.path_length * 1000) / 1000},
          {"groundtruth", s.groundtruth.string()}, {"estimate", s.estimate.string()}};
}

// Simulates one flight in `during` and writes its bundle and ground truth.
core::StatusOr<SessionSimResult> RunOne(const EurocSpec& spec, const EurocRunOptions& o,
                                        const EurocSession& s, size_t index, const World& before,
                                        const World& during, const Renderer& renderer,
                                        const fs::path& dir) {
  auto gt = core::ReadTum(o.data_dir / s.groundtruth);
  if (!gt.ok()) return gt.status();
  auto est = core::ReadTum(o.data_dir / s.estimate);
  if (!est.ok()) return est.status();
  auto base = CropToEstimate(*gt, *est);
  if (!base.ok()) return core::InvalidArgument(s.name + ": " + base.status().message());
  SessionSimOptions so;
  so.camera = EurocCamera(o.width > 0 ? o.width : spec.width, o.height > 0 ? o.height : spec.height);
  so.stereo = o.stereo;
  if (o.stereo) so.camera.stereo_baseline = 0.11;
  so.angle_from_heading = false;  // a flying camera: the full rotation angle counts
  so.keyframe_distance = spec.keyframe_distance;
  so.keyframe_angle_deg = spec.keyframe_angle_deg;
  so.keyframe_max_interval = 1e9;  // hovering adds no vertices
  so.odometry_source = *est;
  so.seed = o.seed * 1000 + index;
  so.name = "euroc " + s.name;
  so.id = DeterministicUuid("euroc/" + std::to_string(o.seed) + "/" + s.name);
  so.started_at_ms = 1767225600000 + (s.day - 1) * 86400000LL + static_cast<int64_t>(index) * 3600000LL;
  so = FitKeyframes(*base, so, o.max_keyframes > 0 ? o.max_keyframes : spec.max_keyframes);
  auto r = SimulateSession(renderer, during, *base, so);
  if (!r.ok()) return core::Status(r.status().code(), s.name + ": " + r.status().message());
  EXOMAP_RETURN_IF_ERROR(client::WriteBundle(r->session, dir));
  EXOMAP_RETURN_IF_ERROR(WriteGroundTruth(dir, *r, before, during, o.ground_truth));
  r->session.keyframes.clear();
  return r;
}

}  // namespace

core::StatusOr<EurocSpec> LoadEurocSpec(const fs::path& dir) {
  const fs::path file = dir / "euroc.yaml";
  if (!fs::exists(file)) return core::NotFound("no EuRoC scenario file " + file.string());
  EurocSpec s;
  try {
    const YAML::Node n = YAML::LoadFile(file.string());
    if (!n["world"]) return core::InvalidArgument(file.string() + ": missing 'world'");
    s.world = dir / n["world"].as<std::string>();
    for (const auto& e : n["sessions"]) {
      EurocSession es;
      if (!e["name"] || !e["groundtruth"] || !e["estimate"]) {
        return core::InvalidArgument(file.string() +
                                     ": each session needs name, groundtruth and estimate");
      }
      es.name = e["name"].as<std::string>();
      es.groundtruth = e["groundtruth"].as<std::string>();
      es.estimate = e["estimate"].as<std::string>();
      if (e["changes"]) es.changes = dir / e["changes"].as<std::string>();
      if (e["day"]) es.day = e["day"].as<int>();
      if (e["area"]) es.area = e["area"].as<int>();
      s.sessions.push_back(es);
    }
    if (const auto o = n["options"]) {
      if (o["width"]) s.width = o["width"].as<int>();
      if (o["height"]) s.height = o["height"].as<int>();
      if (o["keyframe_distance"]) s.keyframe_distance = o["keyframe_distance"].as<double>();
      if (o["keyframe_angle_deg"]) s.keyframe_angle_deg = o["keyframe_angle_deg"].as<double>();
      if (o["max_keyframes"]) s.max_keyframes = o["max_keyframes"].as<int>();
    }
  } catch (const YAML::Exception& e) {
    return core::InvalidArgument(file.string() + ": " + e.what());
  }
  if (s.sessions.empty()) return core::InvalidArgument(file.string() + ": no sessions");
  if (s.width <= 0 || s.height <= 0 || !(s.keyframe_distance > 0) || s.max_keyframes < 2) {
    return core::InvalidArgument(file.string() +
                                 ": options need width, height > 0, keyframe_distance > 0 and "
                                 "max_keyframes >= 2");
  }
  return s;
}

core::Status CheckEurocData(const EurocSpec& spec, const fs::path& data_dir) {
  if (data_dir.empty()) {
    return core::InvalidArgument("no EuRoC data folder given: pass --data DIR where DIR holds "
                                 "euroc_groundtruth/ and euroc_estimates/");
  }
  for (const EurocSession& s : spec.sessions) {
    for (const fs::path& rel : {s.groundtruth, s.estimate}) {
      if (!fs::exists(data_dir / rel)) {
        return core::NotFound("EuRoC data missing: " + (data_dir / rel).string() +
                              " does not exist. The euroc scenario needs the real EuRoC ground "
                              "truth and estimates; pass --data DIR where DIR holds "
                              "euroc_groundtruth/ and euroc_estimates/ (exomap-sim's default is the "
                              "real-data folder EXOMAP_DATA_DIR the build was configured with, "
                              "see docs/benchmarks.md)");
      }
    }
  }
  return core::Status::Ok();
}

core::CameraCalibration EurocCamera(int width, int height) {
  core::CameraCalibration c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 458.0 * width / 640.0;
  c.cx = 0.5 * width - 0.5;
  c.cy = 0.5 * height - 0.5;
  c.depth_scale = 1000.0;
  // cam0 T_BS of the EuRoC VI-sensor (euroc_images/*/cam0/sensor.yaml): camera in body.
  Eigen::Matrix4d T;
  T << 0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,  //
      0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,       //
      -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,   //
      0, 0, 0, 1;
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = Eigen::Quaterniond(T.topLeftCorner<3, 3>()).normalized().toRotationMatrix();
  iso.translation() = T.topRightCorner<3, 1>();
  c.T_base_camera = core::Pose::FromIsometry(iso);
  return c;
}

core::StatusOr<Trajectory> CropToEstimate(const Trajectory& gt, const Trajectory& est) {
  if (gt.empty() || est.empty()) return core::InvalidArgument("empty trajectory");
  const double t0 = std::max(gt.front().t, est.front().t);
  const double t1 = std::min(gt.back().t, est.back().t);
  if (t1 - t0 < 2.0) {
    return core::InvalidArgument("the estimate and the ground truth overlap by less than 2 s");
  }
  Trajectory out;
  for (const StampedPose& p : gt) {
    if (p.t >= t0 && p.t <= t1) out.push_back(p);
  }
  return out;
}

SessionSimOptions FitKeyframes(const Trajectory& base, SessionSimOptions o, int max_keyframes) {
  o.max_keyframes = 0;
  for (int i = 0; i < 60 && max_keyframes > 0; ++i) {
    if (static_cast<int>(SelectKeyframes(base, o).size()) <= max_keyframes) break;
    o.keyframe_distance *= 1.1;
    o.keyframe_angle_deg *= 1.1;
  }
  o.max_keyframes = max_keyframes;  // a hard stop, should the growth above not suffice
  return o;
}

core::StatusOr<ScenarioRunResult> RunEurocScenario(const EurocRunOptions& o, const fs::path& out) {
  auto spec = LoadEurocSpec(o.scenario_dir);
  if (!spec.ok()) return spec.status();
  EXOMAP_RETURN_IF_ERROR(CheckEurocData(*spec, o.data_dir));
  auto world = LoadWorldYaml(spec->world);
  if (!world.ok()) return world.status();
  World current = *world;
  std::unique_ptr<Renderer> renderer;
  ScenarioRunResult run;
  nlohmann::json sessions = nlohmann::json::array();
  for (size_t i = 0; i < spec->sessions.size(); ++i) {
    const EurocSession& s = spec->sessions[i];
    const World before = current;
    if (!s.changes.empty()) {
      auto changes = LoadChangesYaml(s.changes);
      if (!changes.ok()) return changes.status();
      auto changed = ApplyChanges(current, *changes);
      if (!changed.ok()) {
        return core::InvalidArgument(s.changes.string() + ": " + changed.status().message());
      }
      current = *changed;
      renderer.reset();
    }
    if (!Wanted(o, s.name)) continue;
    if (!renderer) {
      auto r = Renderer::Create(current);
      if (!r.ok()) return r.status();
      renderer = std::move(*r);
    }
    auto r = RunOne(*spec, o, s, i, before, current, *renderer, out / s.name);
    if (!r.ok()) return r.status();
    sessions.push_back(SessionJson(s, *r, "euroc " + s.name));
    run.dirs.push_back(out / s.name);
    run.sessions.push_back(std::move(*r));
  }
  if (run.sessions.empty()) return core::InvalidArgument("no EuRoC session matched the selection");
  const nlohmann::json doc = {{"scenario", "euroc"}, {"seed", o.seed}, {"sessions", sessions}};
  std::ofstream f(out / "scenario.json", std::ios::trunc);
  if (!f) return core::NotFound("cannot write " + (out / "scenario.json").string());
  f << doc.dump(2) << "\n";
  return run;
}

}  // namespace exomap::sim
