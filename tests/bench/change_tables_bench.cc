// Paper Tables II and III on the simulator: generates the `human` and `exo` scenarios,
// merges their sessions with MapMerger into a temporary SqliteStore (as merge_bench does),
// builds each session's octree from its MERGED poses (ground-truth poses where a session
// was not merged, labelled; the walker's body carved free as the daemon does), and evaluates
//   Table II:  DetectChanges for every same-area pair across days, both directions, against
//              the changed object surfaces between the two worlds (precision, recall over
//              the octrees' points as the paper defines it, F, Chamfer; 5 cm threshold;
//              region = 0.3 m around true changes);
//   Table III: the lifelong octree's occupied voxel centres against the world's surfaces
//              (point-to-point mean, median, max, 90th percentile).
// Before scoring, each row's octrees are moved into the world by the rigid transform that
// best aligns its sessions' vertex positions with the ground truth (AlignedToTruth), refined
// by ICP of its octrees onto the world's surfaces (RefineByIcp), as the paper aligned its
// outputs to the ground-truth scans.
// Usage: change_tables_bench [--scenario human|exo|all] [--seed N] [--keep DIR]
//                            [--gt-poses-only] [--min-blob N] [--min-occupied P] [--max-free P]
//                            [--surface-tolerance N]
// --keep DIR keeps (and on later runs reuses) the simulated bundles in DIR/<scenario>.
#include <Eigen/Geometry>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "client/bundle/bundle.h"
#include "core/change/body_carving.h"
#include "core/change/change_detection.h"
#include "core/common/stopwatch.h"
#include "core/eval/change_metrics.h"
#include "core/eval/map_metrics.h"
#include "core/eval/point_index.h"
#include "core/eval/trajectory_metrics.h"
#include "core/merge/map_merger.h"
#include "tests/core/merge/merge_test_world.h"
#include "sim/changes.h"
#include "sim/mesh.h"
#include "sim/scenario.h"
#include "sim/trajectory.h"

namespace exomap {
namespace {

using core::change::ChangeOptions;
using OcTreePtr = std::unique_ptr<octomap::OcTree>;

ChangeOptions g_change_options;  // set from the command line

struct SessionData {
  sim::ScenarioSession spec;
  core::Session session;  // with keyframe clouds, read back from the bundle
  sim::Trajectory truth;  // world-frame base poses per vertex
  sim::World world;       // the world during the walk
  bool merged = false;    // false: its octree uses ground-truth poses
  OcTreePtr octree;       // map frame
};

struct ScenarioData {
  std::string name;
  std::vector<SessionData> sessions;
  Eigen::Isometry3d world_T_map = Eigen::Isometry3d::Identity();  // first session's map
  core::MapState state;
  double merge_seconds = 0, octree_seconds = 0;
};

// The worlds during each session (changes applied in order, as RunScenario does).
core::StatusOr<std::vector<sim::World>> WorldsDuring(const sim::ScenarioSpec& spec) {
  auto world = sim::LoadWorldYaml(spec.world);
  if (!world.ok()) return world.status();
  std::vector<sim::World> worlds;
  sim::World current = *world;
  for (const auto& s : spec.sessions) {
    if (!s.changes.empty()) {
      auto changes = sim::LoadChangesYaml(s.changes);
      if (!changes.ok()) return changes.status();
      auto changed = sim::ApplyChanges(current, *changes);
      if (!changed.ok()) return changed.status();
      current = *changed;
    }
    worlds.push_back(current);
  }
  return worlds;
}

// Stores every session, computes features, trains a vocabulary and merges in order.
core::Status Merge(ScenarioData* data, core::SessionStore& store) {
  const core::Stopwatch watch;
  std::vector<std::string> ids;
  for (auto& s : data->sessions) {
    auto put = store.PutSession(s.session, "digest-" + s.spec.name);
    if (!put.ok()) return put.status();
    ids.push_back(s.session.header.id);
    auto f = core::merge::ComputeKeyframeFeatures(store, ids.back(), nullptr);
    if (!f.ok()) return f.status();
  }
  auto vocabulary = core::merge::TrainVocabularyFromSessions(store, ids, {});
  if (!vocabulary.ok()) return vocabulary.status();
  core::merge::MapMerger merger;
  for (const auto& id : ids) {
    auto f = core::merge::ComputeKeyframeFeatures(store, id, &*vocabulary);
    if (!f.ok()) return f.status();
  }
  EXOMAP_RETURN_IF_ERROR(merger.Rebuild(store, core::MapState{}, *vocabulary));
  for (auto& s : data->sessions) {
    auto r = merger.Merge(store, data->state, s.session.header.id);
    if (!r.ok()) return r.status();
    std::fprintf(stderr, "  merge %s: %s%s (%d edges, %.1f s)\n", s.spec.name.c_str(),
                 core::SessionStateName(r->session_state),
                 r->accepted ? "" : (" — " + r->reason).c_str(), r->diagnostics.edges_added,
                 r->diagnostics.seconds.total);
    if (!r->accepted) continue;
    EXOMAP_RETURN_IF_ERROR(merger.Commit(*r));
    data->state = r->state;
    s.merged = r->session_state == core::SessionState::kMerged;
    for (auto& earlier : data->sessions) {  // formerly disconnected sessions this one linked
      for (const auto& id : r->linked_sessions) {
        if (earlier.session.header.id != id) continue;
        earlier.merged = true;
        std::fprintf(stderr, "    and linked %s to the map\n", earlier.spec.name.c_str());
      }
    }
  }
  data->merge_seconds = watch.Seconds();
  return core::Status::Ok();
}

// T_map_base of vertex i: merged pose, or the ground truth moved into the map frame.
core::Pose VertexPose(const ScenarioData& data, const SessionData& s, size_t i) {
  if (s.merged) return data.state.poses.at({s.session.header.id, s.session.header.vertices[i].id});
  return core::Pose::FromIsometry(data.world_T_map.inverse() * s.truth[i].pose.ToIsometry());
}

// Prints each merged session's placement error: the mean and largest distance between its
// merged vertex positions and the ground truth in the map frame (the first session's).
void PrintPlacement(const ScenarioData& data) {
  for (const auto& s : data.sessions) {
    if (!s.merged) continue;
    double sum = 0, worst = 0;
    for (size_t i = 0; i < s.truth.size(); ++i) {
      const Eigen::Vector3d truth =
          (data.world_T_map.inverse() * s.truth[i].pose.ToIsometry()).translation();
      const double e = (VertexPose(data, s, i).translation - truth).norm();
      sum += e;
      worst = std::max(worst, e);
    }
    std::fprintf(stderr, "  %s placed %.3f m off on average (at most %.3f m)\n",
                 s.spec.name.c_str(), sum / double(s.truth.size()), worst);
  }
}

core::Status BuildOctrees(ScenarioData* data, bool ground_truth_poses) {
  const core::Stopwatch watch;
  for (auto& s : data->sessions) {
    if (ground_truth_poses) s.merged = false;
    const auto& header = s.session.header;
    if (s.truth.size() != header.vertices.size())
      return core::Internal(s.spec.name + ": ground truth and vertices differ in number");
    std::map<int64_t, size_t> index;
    for (size_t i = 0; i < header.vertices.size(); ++i) index[header.vertices[i].id] = i;
    std::vector<core::change::PlacedScan> scans;
    for (const auto& kf : s.session.keyframes) {
      scans.push_back(core::change::PlaceKeyframeScan(VertexPose(*data, s, index.at(kf.vertex_id)),
                                                      header.camera.T_base_camera, kf.cloud));
    }
    auto tree = core::change::BuildSessionOctree(scans, {});
    if (!tree.ok()) return tree.status();
    std::vector<Eigen::Vector3d> walked;  // as the daemon does (server/map_layers.cc)
    for (size_t i = 0; i < header.vertices.size(); ++i)
      walked.push_back(VertexPose(*data, s, i).translation);
    core::change::CarveWalkedVolume(**tree, walked, {});
    s.octree = std::move(*tree);
  }
  data->octree_seconds = watch.Seconds();
  return core::Status::Ok();
}

// world_T_map of the first session, from scenario.json.
core::StatusOr<Eigen::Isometry3d> FirstWorldTMap(const std::filesystem::path& out) {
  std::ifstream in(out / "scenario.json");
  if (!in) return core::NotFound("no " + (out / "scenario.json").string());
  const auto j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) return core::InvalidArgument("scenario.json does not parse");
  const auto v = j["sessions"][0]["world_T_map"].get<std::vector<double>>();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(v[6], v[3], v[4], v[5]).toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

// Simulates the scenario into `out` (or reuses it when out/scenario.json exists and
// `reuse`), and reads the bundles and their ground truth back.
core::StatusOr<ScenarioData> Prepare(const std::string& name, uint64_t seed,
                                     const std::filesystem::path& out, bool reuse) {
  auto spec =
      sim::LoadScenario(std::filesystem::path(EXOMAP_SOURCE_DIR) / "sim/scenarios" / name);
  if (!spec.ok()) return spec.status();
  auto worlds = WorldsDuring(*spec);
  if (!worlds.ok()) return worlds.status();
  if (!reuse || !std::filesystem::exists(out / "scenario.json")) {
    const core::Stopwatch watch;
    auto run = sim::RunScenario(*spec, seed, out);
    if (!run.ok()) return run.status();
    std::fprintf(stderr, "%s: simulated %zu sessions in %.0f s\n", name.c_str(),
                 run->sessions.size(), watch.Seconds());
  }
  ScenarioData data;
  data.name = name;
  auto world_T_map = FirstWorldTMap(out);
  if (!world_T_map.ok()) return world_T_map.status();
  data.world_T_map = *world_T_map;
  for (size_t i = 0; i < spec->sessions.size(); ++i) {
    const auto dir = out / spec->sessions[i].name;
    auto session = client::ReadBundle(dir);
    if (!session.ok()) return session.status();
    auto truth = core::ReadTum(dir / "ground_truth" / "poses.txt");
    if (!truth.ok()) return truth.status();
    data.sessions.push_back(
        {spec->sessions[i], std::move(*session), std::move(*truth), (*worlds)[i], false, nullptr});
  }
  return data;
}

// The rigid transform that best takes the sessions' vertex positions (merged, or ground
// truth where not merged) onto their true positions: the paper aligned its outputs to the
// ground-truth scans before scoring them. Falls back to the first session's start.
Eigen::Isometry3d AlignedToTruth(const ScenarioData& data,
                                 const std::vector<const SessionData*>& sessions) {
  std::vector<Eigen::Vector3d> estimate, truth;
  for (const auto* s : sessions) {
    for (size_t i = 0; i < s->truth.size(); ++i) {
      estimate.push_back(VertexPose(data, *s, i).translation);
      truth.push_back(s->truth[i].pose.translation);
    }
  }
  auto alignment = core::AlignPoints(estimate, truth, /*with_scale=*/false);
  if (!alignment.ok() || alignment->degenerate) return data.world_T_map;
  return alignment->T_gt_est;
}

// Refines world_T_map by point-to-point ICP of the occupied voxel centres of `trees` (map
// frame) onto `world`'s surfaces (2 cm samples in `bounds`), rejecting pairs over 0.2 m
// apart (the changed objects, the unscanned): the alignment to the ground-truth scans the
// paper did before scoring.
Eigen::Isometry3d RefineByIcp(Eigen::Isometry3d world_T_map,
                              const std::vector<const octomap::OcTree*>& trees,
                              const sim::World& world, const Eigen::AlignedBox3f& bounds) {
  std::vector<Eigen::Vector3f> map_points;
  for (const auto* tree : trees) {
    const auto centres = core::change::OccupiedVoxelCenters(*tree);
    const size_t step = std::max<size_t>(1, centres.size() / 20000);
    for (size_t i = 0; i < centres.size(); i += step) map_points.push_back(centres[i]);
  }
  const core::PointIndex surfaces(sim::SampleSurfaces(sim::BuildMesh(world), 0.02, bounds));
  for (int iteration = 0; iteration < 30; ++iteration) {
    std::vector<Eigen::Vector3d> from, to;
    for (const auto& p : map_points) {
      const Eigen::Vector3f w = world_T_map.cast<float>() * p;
      const Eigen::Vector3f* nearest = surfaces.NearestPoint(w);
      if (nearest == nullptr || (*nearest - w).norm() > 0.2f) continue;
      from.push_back(w.cast<double>());
      to.push_back(nearest->cast<double>());
    }
    auto step = core::AlignPoints(from, to, /*with_scale=*/false);
    if (!step.ok() || step->degenerate) break;
    world_T_map = step->T_gt_est * world_T_map;
    const double angle = Eigen::AngleAxisd(step->T_gt_est.linear()).angle();
    if (step->T_gt_est.translation().norm() < 1e-4 && angle < 1e-5) break;
  }
  return world_T_map;
}

std::vector<Eigen::Vector3f> ToWorld(const Eigen::Isometry3d& world_T_map,
                                     const octomap::OcTree& tree) {
  const Eigen::Isometry3f T = world_T_map.cast<float>();
  auto points = core::change::OccupiedVoxelCenters(tree);
  for (auto& p : points) p = T * p;
  return points;
}

// The walked area of the sessions plus `margin` metres (the simulator's changes.ply uses 2 m;
// the map's ground truth needs the sensor's reach, OctreeOptions::max_range, and more).
Eigen::AlignedBox3f Bounds(const std::vector<const SessionData*>& sessions, double margin = 2.0) {
  Eigen::AlignedBox3f box;
  for (const auto* s : sessions) box.extend(sim::GroundTruthBounds(s->world, s->truth, margin));
  return box;
}

// How many ground-truth change points of `label` fall in voxels `tree` observed (free or
// occupied): the removed surfaces the current session looked at, the added ones the prior did.
size_t ObservedIn(const Eigen::Isometry3d& world_T_map, const sim::ChangeCloud& gt,
                  int32_t label, const octomap::OcTree& tree) {
  const Eigen::Isometry3f map_T_world = world_T_map.inverse().cast<float>();
  size_t count = 0;
  for (size_t i = 0; i < gt.points.size(); ++i) {
    const Eigen::Vector3f m = map_T_world * gt.points[i];
    if (gt.labels[i] == label && tree.search(m.x(), m.y(), m.z())) ++count;
  }
  return count;
}

// Why the misses were missed: the state, in the other session's octree `other`, of the
// unchanged points within 5 cm of a true change of `label` (unknown / occupied / free / in
// between, by the change options' evidence thresholds).
std::string MissedBecause(const Eigen::Isometry3d& world_T_map,
                          const std::vector<Eigen::Vector3f>& unchanged, const sim::ChangeCloud& gt,
                          int32_t label, const octomap::OcTree& other) {
  std::vector<Eigen::Vector3f> truth;
  for (size_t i = 0; i < gt.points.size(); ++i) {
    if (gt.labels[i] == label) truth.push_back(gt.points[i]);
  }
  if (truth.empty()) return "";
  const core::PointIndex index(truth);
  const Eigen::Isometry3f map_T_world = world_T_map.inverse().cast<float>();
  size_t unknown = 0, occupied = 0, free = 0, between = 0;
  for (const auto& u : unchanged) {
    if (!index.AnyWithin(u, 0.05)) continue;
    const Eigen::Vector3f m = map_T_world * u;
    const octomap::OcTreeNode* n = other.search(m.x(), m.y(), m.z());
    if (!n) {
      ++unknown;
    } else if (n->getOccupancy() > g_change_options.min_occupied_probability) {
      ++occupied;
    } else if (n->getOccupancy() < g_change_options.max_free_probability) {
      ++free;
    } else {
      ++between;
    }
  }
  char text[160];
  std::snprintf(text, sizeof text, "misses: %zu unobserved, %zu occupied, %zu free, %zu unsure",
                unknown, occupied, free, between);
  return text;
}

void TableII(const ScenarioData& data, const char* poses) {
  std::printf(
      "\nTable II (%s, octrees from %s poses): precision recall F-score Chamfer[m] "
      "| coverage of all ground truth | detected in/out of region | time[s]\n",
      data.name.c_str(), poses);
  for (const auto& p : data.sessions) {
    for (const auto& c : data.sessions) {
      if (p.spec.area != c.spec.area || p.spec.day == c.spec.day) continue;
      auto r = core::change::DetectChanges(p.octree.get(), *c.octree, g_change_options);
      if (!r.ok()) continue;
      const auto gt = sim::ChangedSurfaces(p.world, c.world, 0.01, Bounds({&p, &c}));
      const Eigen::Isometry3d world_T_map = RefineByIcp(
          AlignedToTruth(data, {&p, &c}), {p.octree.get(), c.octree.get()}, c.world,
          Bounds({&p, &c}, 6.0));
      const auto added = ToWorld(world_T_map, *r->added), removed = ToWorld(world_T_map, *r->removed);
      const core::UnchangedPoints unchanged{
          core::PointsNotIn(ToWorld(world_T_map, *p.octree), removed),
          core::PointsNotIn(ToWorld(world_T_map, *c.octree), added)};
      auto e = core::EvaluateChanges(added, removed, gt.points, gt.labels, {}, &unchanged);
      if (!e.ok()) continue;
      const auto& a = e->all;
      std::printf(
          "  %-8s -> %-8s %5.1f %% %5.1f %% %5.1f %% %.3f | %5.1f %% | %zu / %zu | %.2f%s%s\n",
          p.spec.name.c_str(), c.spec.name.c_str(), 100 * a.precision, 100 * a.recall,
          100 * a.f_score, a.chamfer, 100 * a.coverage, a.detected, a.outside_region, r->seconds,
          p.merged ? "" : " [prior: gt poses]", c.merged ? "" : " [current: gt poses]");
      for (const auto* kind : {&e->added, &e->removed}) {
        const bool is_added = kind == &e->added;
        const size_t observed = is_added ? ObservedIn(world_T_map, gt, sim::kChangeAdded, *p.octree)
                                         : ObservedIn(world_T_map, gt, sim::kChangeRemoved, *c.octree);
        const std::string missed =
            is_added ? MissedBecause(world_T_map, unchanged.after, gt, sim::kChangeAdded, *p.octree)
                     : MissedBecause(world_T_map, unchanged.before, gt, sim::kChangeRemoved, *c.octree);
        std::printf(
            "      %-7s P %5.1f %%  R %5.1f %%  (TP %zu, FP %zu, FN %zu; %zu of %zu true points "
            "in voxels the %s session observed; %s there)\n",
            is_added ? "added" : "removed", 100 * kind->precision, 100 * kind->recall,
            kind->true_positives, kind->detected - kind->true_positives, kind->false_negatives,
            observed, kind->ground_truth, is_added ? "prior" : "current", missed.c_str());
      }
    }
  }
}

// Folds the sessions' octrees in merge order and scores the result against `world`.
// The sessions' submap points (map frame, their octree poses) that fall in an occupied
// voxel of `lifelong`: the merged point-cloud map with the change-detected parts removed.
std::vector<Eigen::Vector3f> KeptCloudPoints(const ScenarioData& data,
                                             const std::vector<const SessionData*>& sessions,
                                             const octomap::OcTree& lifelong) {
  std::vector<Eigen::Vector3f> kept;
  for (const auto* s : sessions) {
    const auto& header = s->session.header;
    std::map<int64_t, size_t> index;
    for (size_t i = 0; i < header.vertices.size(); ++i) index[header.vertices[i].id] = i;
    for (const auto& kf : s->session.keyframes) {
      const auto scan = core::change::PlaceKeyframeScan(
          VertexPose(data, *s, index.at(kf.vertex_id)), header.camera.T_base_camera, kf.cloud);
      for (const auto& p : scan.points) {
        const octomap::OcTreeNode* node = lifelong.search(p.x(), p.y(), p.z());
        if (node && lifelong.isNodeOccupied(node)) kept.push_back(p);
      }
    }
  }
  return kept;
}

void PrintQuality(const char* what, const std::vector<Eigen::Vector3f>& points,
                  const std::vector<Eigen::Vector3f>& gt) {
  auto q = core::EvaluateMap(points, gt);
  if (!q.ok()) return;
  std::printf("      %-34s %.3f  %.3f  %.3f  %.3f  (%zu points)\n", what, q->mean, q->median,
              q->max, q->p90, q->points);
}

// Folds the sessions' octrees in merge order and scores the result against `world`.
void MapRow(const ScenarioData& data, const std::vector<const SessionData*>& sessions,
            const sim::World& world, const std::string& label) {
  std::vector<const octomap::OcTree*> chain;
  for (const auto* s : sessions) chain.push_back(s->octree.get());
  auto lifelong = core::change::ReplayLifelong(nullptr, chain, g_change_options);
  if (!lifelong.ok()) return;
  const auto gt = sim::SampleSurfaces(sim::BuildMesh(world), 0.01, Bounds(sessions, 6.0));
  const Eigen::Isometry3d world_T_map =
      RefineByIcp(AlignedToTruth(data, sessions), chain, world, Bounds(sessions, 6.0));
  const auto voxels = ToWorld(world_T_map, *lifelong->lifelong);
  auto cloud = KeptCloudPoints(data, sessions, *lifelong->lifelong);
  const Eigen::Isometry3f T = world_T_map.cast<float>();
  for (auto& p : cloud) p = T * p;
  std::printf("  %s\n", label.c_str());
  PrintQuality("voxel centres", voxels, gt);
  PrintQuality("cloud points in occupied voxels", cloud, gt);
}

void TableIII(const ScenarioData& data, const char* poses) {
  std::printf("\nTable III (%s, %s poses): mean median max 90%% [m]\n", data.name.c_str(), poses);
  std::map<int, std::vector<const SessionData*>> by_day;
  std::vector<const SessionData*> all;
  for (const auto& s : data.sessions) by_day[s.spec.day].push_back(&s), all.push_back(&s);
  auto names = [](const std::vector<const SessionData*>& v) {
    std::string n;
    for (const auto* s : v) n += (n.empty() ? "" : " + ") + s->spec.name;
    return n;
  };
  for (const auto& [day, sessions] : by_day) {
    MapRow(data, sessions, sessions.back()->world, names(sessions));
  }
  if (by_day.size() > 1) MapRow(data, all, all.back()->world, names(all));
}

int Run(const std::string& name, uint64_t seed, const std::filesystem::path& keep, bool gt_only) {
  const auto out = keep.empty() ? std::filesystem::temp_directory_path() /
                                      ("exomap_tables_" + name + "_" + std::to_string(getpid()))
                                : keep / name;
  auto data = Prepare(name, seed, out, /*reuse=*/!keep.empty());
  if (!data.ok()) return std::fprintf(stderr, "%s\n", data.status().ToString().c_str()), 1;
  auto store = core::merge::testing::OpenTempStore("tables_" + name);
  if (!store.ok()) return 1;
  if (!gt_only) {
    const core::Status merged = Merge(&*data, *(*store)->store);
    if (!merged.ok()) std::fprintf(stderr, "merge failed: %s\n", merged.ToString().c_str());
    PrintPlacement(*data);
  }
  for (bool gt_poses : {false, true}) {
    if (gt_only && !gt_poses) continue;
    if (!BuildOctrees(&*data, gt_poses).ok()) return 1;
    const char* poses = gt_poses ? "ground-truth" : "merged";
    std::fprintf(stderr, "%s: merge %.0f s, octrees (%s poses) %.1f s\n", name.c_str(),
                 data->merge_seconds, poses, data->octree_seconds);
    if (name == "human") TableII(*data, poses);
    TableIII(*data, poses);
  }
  if (keep.empty()) std::filesystem::remove_all(out);
  return 0;
}

}  // namespace
}  // namespace exomap

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // rows appear as they are computed
  std::string scenario = "all";
  uint64_t seed = 1;
  std::filesystem::path keep;
  bool gt_only = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--gt-poses-only")) gt_only = true;
    if (i + 1 >= argc) break;
    if (!std::strcmp(argv[i], "--scenario")) scenario = argv[i + 1];
    if (!std::strcmp(argv[i], "--seed")) seed = std::stoull(argv[i + 1]);
    if (!std::strcmp(argv[i], "--keep")) keep = argv[i + 1];
    auto& o = exomap::g_change_options;
    if (!std::strcmp(argv[i], "--min-blob")) o.min_blob_voxels = std::stoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--surface-tolerance"))
      o.surface_tolerance_voxels = std::stoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--min-occupied"))
      o.min_occupied_probability = std::stod(argv[i + 1]);
    if (!std::strcmp(argv[i], "--max-free")) o.max_free_probability = std::stod(argv[i + 1]);
  }
  int status = 0;
  for (const char* name : {"human", "exo"}) {
    if (scenario == "all" || scenario == name) status |= exomap::Run(name, seed, keep, gt_only);
  }
  return status;
}
