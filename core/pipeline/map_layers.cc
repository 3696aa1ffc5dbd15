#include "core/pipeline/map_layers.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <set>

#include "core/common/stopwatch.h"
#include "core/pipeline/layer_parts.h"

namespace exomap::core::pipeline {
namespace {

// The map-frame sessions, other than the merged one, whose place in the fold changed: moved
// beyond the tolerance, or linked to the map by this merge.
std::vector<std::string> MovedSessions(const MapState& head, const MapState& next,
                                       const std::string& merged,
                                       const change::MoveTolerance& tolerance) {
  std::vector<std::string> moved;
  for (const std::string& id : change::SessionsMoved(head, next, tolerance)) {
    if (InMapFrame(next, id)) moved.push_back(id);
  }
  for (const std::string& id : next.sessions) {
    if (id != merged && InMapFrame(next, id) && !InMapFrame(head, id)) moved.push_back(id);
  }
  return moved;
}

// Whether `before` (a settled layer's sessions) is where the settled sessions of `next`
// begin, at the same poses: then the layer only needs the rest folded in.
bool LeadsUp(const SettledSessions& before, bool has_layer, const MapState& next,
             const std::vector<std::string>& settled_ids) {
  if (!before.ids.empty() && !has_layer) return false;
  if (before.ids.size() > settled_ids.size()) return false;
  if (!std::equal(before.ids.begin(), before.ids.end(), settled_ids.begin())) return false;
  return PoseDigest(next, before.ids) == before.pose_digest;
}

Eigen::AlignedBox3d Union(const std::vector<Eigen::AlignedBox3d>& boxes) {
  Eigen::AlignedBox3d all;  // empty
  for (const Eigen::AlignedBox3d& box : boxes) all.extend(box);
  return all;
}

// The baseline casts every moved session's rays again.
SessionMapsOptions SessionMapsFor(const MapLayerOptions& options) {
  SessionMapsOptions maps = options.session_maps;
  maps.always_cast_rays = maps.always_cast_rays || options.full_replay;
  return maps;
}

}  // namespace

MapLayerBuilder::MapLayerBuilder(MapLayerOptions options)
    : options_(std::move(options)), session_maps_(SessionMapsFor(options_)) {}

void MapLayerBuilder::Reset(MapLayers layers) {
  head_ = std::move(layers);
  if (SettledOutOfMemory()) head_.settled.reset();
}

void MapLayerBuilder::Accept(MapLayers layers) {
  head_ = std::move(layers);
  if (SettledOutOfMemory()) head_.settled.reset();
}

Status MapLayerBuilder::RestoreSettled() {
  if (!SettledOutOfMemory() || head_.settled || head_.settled_sessions.ids.empty()) {
    return Status::Ok();
  }
  StatusOr<std::shared_ptr<const octomap::OcTree>> settled = settled_loader_(head_.version);
  if (!settled.ok()) return settled.status();
  head_.settled = std::move(settled).value();  // null: folded again from the sessions
  return Status::Ok();
}

StatusOr<std::shared_ptr<const octomap::OcTree>> MapLayerBuilder::OctreeOf(
    SessionStore& store, const MapState& state, const std::string& session_id) {
  auto placed = placed_.find(session_id);
  if (placed != placed_.end()) return placed->second;
  return session_maps_.At(store, session_id, SessionPoses(state, session_id));
}

MapLayerBuilder::FoldPlan MapLayerBuilder::PlanFold(const MapState& head, const MapState& next,
                                                    const std::string& session_id) const {
  const std::vector<std::string> map_frame = MapFrameSessions(next);
  const size_t active = options_.active_sessions > 0 && !options_.full_replay
                            ? static_cast<size_t>(options_.active_sessions)
                            : map_frame.size();
  const size_t settled_count = map_frame.size() > active ? map_frame.size() - active : 0;
  FoldPlan plan;
  plan.settled_ids.assign(map_frame.begin(), map_frame.begin() + settled_count);
  plan.active_ids.assign(map_frame.begin() + settled_count, map_frame.end());
  plan.moved = MovedSessions(head, next, session_id, options_.move_tolerance);
  const SettledSessions& before = head_.settled_sessions;
  const bool leads_up = LeadsUp(before, head_.settled != nullptr, next, plan.settled_ids);
  plan.settle_from = leads_up ? before.ids.size() : 0;
  plan.settled_rebuilt = !leads_up;
  plan.refold = !leads_up || !plan.moved.empty() || (head_.lifelong == nullptr && head.version > 0);
  return plan;
}

Status MapLayerBuilder::PlaceAtOnce(SessionStore& store, const MapState& next,
                                    const FoldPlan& plan) {
  std::vector<std::string> ids(plan.settled_ids.begin() + plan.settle_from, plan.settled_ids.end());
  if (plan.refold) ids.insert(ids.end(), plan.active_ids.begin(), plan.active_ids.end());
  ids.push_back(plan.active_ids.back());  // the merged session
  std::set<std::string> seen;
  std::vector<SessionAt> wanted;
  for (const std::string& id : ids) {
    if (seen.insert(id).second) wanted.push_back({id, SessionPoses(next, id)});
  }
  StatusOr<SessionMaps::Placed> placed = session_maps_.PlaceAll(store, wanted, options_.workers);
  if (!placed.ok()) return placed.status();
  placed_ = std::move(placed).value();
  return Status::Ok();
}

Status MapLayerBuilder::Settle(SessionStore& store, const MapState& next, const FoldPlan& plan,
                               MapLayers& layers, LayerUpdateReport& report) {
  const std::vector<std::string>& settled_ids = plan.settled_ids;
  if (plan.settled_rebuilt) {
    spdlog::info(
        "the settled part of the map does not lead up to version {}: folding it again "
        "over {} sessions",
        next.version, settled_ids.size());
  }
  std::shared_ptr<const octomap::OcTree> settled = plan.settled_rebuilt ? nullptr : head_.settled;
  for (size_t i = plan.settle_from; i < settled_ids.size(); ++i) {
    auto tree = OctreeOf(store, next, settled_ids[i]);
    if (!tree.ok()) return tree.status();
    auto step = change::DetectChanges(settled.get(), **tree, options_.change);
    if (!step.ok()) return step.status();
    settled = std::move(step->lifelong);
    ++report.sessions_folded;
  }
  layers.settled = std::move(settled);
  layers.settled_sessions = {settled_ids, PoseDigest(next, settled_ids)};
  return Status::Ok();
}

StatusOr<MapLayers> MapLayerBuilder::Compute(SessionStore& store, const MapState& head,
                                             const MapState& next, const std::string& session_id,
                                             LayerUpdateReport* report) {
  LayerUpdateReport local;
  LayerUpdateReport& r = report ? *report : local;
  // Between merges only the cache, within its bound, keeps session octrees, and the
  // settled layer is kept only when settled_in_memory says so.
  struct DropBetweenMerges {
    MapLayerBuilder& builder;
    ~DropBetweenMerges() {
      builder.placed_.clear();
      if (builder.SettledOutOfMemory()) builder.head_.settled.reset();
    }
  } drop_between_merges{*this};
  EXOMAP_RETURN_IF_ERROR(RestoreSettled());
  MapLayers layers = head_;
  layers.version = next.version;
  layers.removed.reset();
  layers.added.reset();

  StatusOr<std::vector<terrain::PlaceCluster>> clusters = ClustersOf(store, next, options_.terrain);
  if (!clusters.ok()) return clusters.status();
  layers.places = PlacesOf(*clusters, next);
  if (!InMapFrame(next, session_id)) return layers;  // disconnected: the map is unchanged

  // Which sessions settle, which are folded again, and what moved.
  const FoldPlan plan = PlanFold(head, next, session_id);
  const std::vector<std::string>& active_ids = plan.active_ids;
  r.moved = plan.moved;
  r.settled_rebuilt = plan.settled_rebuilt;
  r.replayed = plan.refold;
  Stopwatch stage;
  EXOMAP_RETURN_IF_ERROR(PlaceAtOnce(store, next, plan));
  r.seconds_octree = stage.Seconds();
  stage.Restart();
  EXOMAP_RETURN_IF_ERROR(Settle(store, next, plan, layers, r));
  r.seconds_settle = stage.Seconds();

  // The lifelong map: the new session folded onto head's, or the active sessions re-folded
  // onto the settled layer when the fold before the new session changed.
  stage.Restart();
  std::vector<std::shared_ptr<const octomap::OcTree>> trees;
  for (const std::string& id : r.replayed ? active_ids : std::vector<std::string>{session_id}) {
    auto tree = OctreeOf(store, next, id);
    if (!tree.ok()) return tree.status();
    trees.push_back(*tree);
  }
  r.seconds_octree += stage.Seconds();
  stage.Restart();
  StatusOr<change::ChangeResult> changes = [&]() -> StatusOr<change::ChangeResult> {
    if (!r.replayed)
      return change::DetectChanges(head_.lifelong.get(), *trees.back(), options_.change);
    std::vector<const octomap::OcTree*> raw;
    for (const auto& t : trees) raw.push_back(t.get());
    return change::ReplayLifelong(layers.settled.get(), raw, options_.change);
  }();
  if (!changes.ok()) return changes.status();
  r.seconds_change = stage.Seconds();
  r.sessions_folded += trees.size();
  r.removed_voxels = changes->counts.removed;
  r.added_voxels = changes->counts.added;
  layers.lifelong = std::move(changes->lifelong);
  layers.removed = std::move(changes->removed);
  layers.added = std::move(changes->added);

  // Cells within a stride (and the body) of what the new session and the moved ones cover,
  // at their old places and their new, may change.
  const double margin = options_.terrain.stride + options_.planner.CircumRadius();
  const double lever_arm = options_.session_maps.bend_tolerance.lever_arm;
  std::vector<Eigen::AlignedBox3d> boxes{TreeBox(*trees.back(), margin)};
  std::vector<planning::Region> regions{TreeRegion(*trees.back(), margin)};
  for (const std::string& id : r.moved) {
    auto tree = OctreeOf(store, next, id);
    if (!tree.ok()) return tree.status();
    const double grown = margin + Displacement(head, next, id, lever_arm);
    boxes.push_back(TreeBox(**tree, grown));
    regions.push_back(TreeRegion(**tree, grown));
  }
  const bool incremental =
      head_.elevation != nullptr && !r.settled_rebuilt && !(options_.full_replay && r.replayed);
  if (incremental) r.changed_regions = regions;

  stage.Restart();
  const Eigen::AlignedBox3d changed = Union(boxes);
  layers.elevation = ComputeElevation(*layers.lifelong, *clusters, head_.elevation.get(),
                                      incremental ? &changed : nullptr, options_.terrain);
  r.seconds_terrain = stage.Seconds();

  stage.Restart();
  auto roadmap = ComputeRoadmap(*layers.elevation, *layers.lifelong, next, head_.roadmap.get(),
                                r.changed_regions, options_.planner, &r.roadmap_repaired);
  if (roadmap.ok()) {
    layers.roadmap = std::move(roadmap).value();
  } else {
    // A map with no room for the body (a first short walk) is still a map: PlanPath says so.
    spdlog::warn("map version {} has no roadmap: {}", next.version, roadmap.status().message());
    layers.roadmap.reset();
  }
  r.seconds_roadmap = stage.Seconds();
  r.octrees = session_maps_.TakeCounters();
  return layers;
}

}  // namespace exomap::core::pipeline
