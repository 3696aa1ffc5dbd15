#include "core/pipeline/session_maps.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "core/change/submap_placement.h"

namespace exomap::core::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

StatusOr<std::shared_ptr<const octomap::OcTree>> SessionMaps::At(
    SessionStore& store, const std::string& session_id, const std::map<int64_t, Pose>& poses) {
  auto cached = cache_.find(session_id);
  if (cached != cache_.end() && cached->second.placed.poses == poses) {
    lru_.splice(lru_.begin(), lru_, cached->second.lru);
    ++counters_.cache_hits;
    return cached->second.placed.tree;
  }
  if (options_.always_cast_rays) {
    StatusOr<SessionSubmap> built = BuildAndStore(store, session_id, poses);
    if (!built.ok()) return built.status();
    Remember(session_id, *built);
    return built->tree;
  }
  StatusOr<SessionSubmap> stored = StoredOrBuilt(store, session_id, poses);
  if (!stored.ok()) return stored.status();
  const auto correction = change::EstimateRigidCorrection(stored->poses, poses,
                                                          options_.bend_tolerance.lever_arm);
  SessionSubmap placed;
  if (correction && correction->identity) {
    placed = std::move(stored).value();
  } else if (correction && correction->worst_residual <= options_.bend_tolerance.distance) {
    const Clock::time_point start = Clock::now();
    placed.poses = poses;
    placed.tree = change::TransformOctree(*stored->tree, correction->T);
    ++counters_.resampled;
    counters_.seconds_resample += SecondsSince(start);
  } else {
    spdlog::debug("session {} bent by {:.3f} m since its submap was built: casting its rays again",
                  session_id, correction ? correction->worst_residual : -1.0);
    StatusOr<SessionSubmap> built = BuildAndStore(store, session_id, poses);
    if (!built.ok()) return built.status();
    placed = std::move(built).value();
  }
  Remember(session_id, placed);
  return placed.tree;
}

StatusOr<SessionSubmap> SessionMaps::StoredOrBuilt(SessionStore& store,
                                                   const std::string& session_id,
                                                   const std::map<int64_t, Pose>& poses) {
  const Clock::time_point start = Clock::now();
  StatusOr<std::string> bytes = store.GetSubmap(session_id);
  if (bytes.status().code() == StatusCode::kNotFound) return BuildAndStore(store, session_id, poses);
  if (!bytes.ok()) return bytes.status();
  StatusOr<SessionSubmap> submap = DeserializeSubmap(*bytes);
  ++counters_.loaded;
  counters_.seconds_load += SecondsSince(start);
  if (!submap.ok()) {
    spdlog::warn("the stored submap of session {} is unreadable ({}); casting its rays again",
                 session_id, submap.status().message());
    return BuildAndStore(store, session_id, poses);
  }
  return submap;
}

StatusOr<SessionSubmap> SessionMaps::BuildAndStore(SessionStore& store,
                                                   const std::string& session_id,
                                                   const std::map<int64_t, Pose>& poses) {
  const Clock::time_point start = Clock::now();
  StatusOr<SessionSubmap> built = BuildSessionSubmap(store, session_id, poses, options_.build);
  if (!built.ok()) return built.status();
  EXOMAP_RETURN_IF_ERROR(store.PutSubmap(session_id, SerializeSubmap(*built)));
  ++counters_.built;
  counters_.seconds_build += SecondsSince(start);
  return built;
}

void SessionMaps::Remember(const std::string& session_id, SessionSubmap placed) {
  auto old = cache_.find(session_id);
  if (old != cache_.end()) {
    cached_bytes_ -= old->second.bytes;
    lru_.erase(old->second.lru);
    cache_.erase(old);
  }
  const size_t bytes = placed.MemoryBytes();
  lru_.push_front(session_id);
  cache_[session_id] = Entry{std::move(placed), bytes, lru_.begin()};
  cached_bytes_ += bytes;
  // The entry just used stays even when it alone exceeds the bound: the caller holds it.
  while (cached_bytes_ > options_.cache_bytes && lru_.size() > 1) {
    auto victim = cache_.find(lru_.back());
    cached_bytes_ -= victim->second.bytes;
    cache_.erase(victim);
    lru_.pop_back();
  }
}

SessionMapCounters SessionMaps::TakeCounters() {
  SessionMapCounters taken = counters_;
  counters_ = {};
  return taken;
}

}  // namespace exomap::core::pipeline
