#include "core/pipeline/session_maps.h"

#include <spdlog/spdlog.h>

#include <optional>

#include "core/change/submap_placement.h"
#include "core/common/parallel.h"
#include "core/common/stopwatch.h"

namespace exomap::core::pipeline {
namespace {

void Add(const SessionMapCounters& part, SessionMapCounters& sum) {
  sum.cache_hits += part.cache_hits;
  sum.resampled += part.resampled;
  sum.built += part.built;
  sum.loaded += part.loaded;
  sum.seconds_build += part.seconds_build;
  sum.seconds_resample += part.seconds_resample;
  sum.seconds_load += part.seconds_load;
}

}  // namespace

const SessionSubmap* SessionMaps::Cached(const std::string& session_id,
                                         const std::map<int64_t, Pose>& poses) {
  auto cached = cache_.find(session_id);
  if (cached == cache_.end() || cached->second.placed.poses != poses) return nullptr;
  lru_.splice(lru_.begin(), lru_, cached->second.lru);
  ++counters_.cache_hits;
  return &cached->second.placed;
}

StatusOr<std::shared_ptr<const octomap::OcTree>> SessionMaps::At(
    SessionStore& store, const std::string& session_id, const std::map<int64_t, Pose>& poses) {
  if (const SessionSubmap* cached = Cached(session_id, poses)) return cached->tree;
  StatusOr<SessionSubmap> placed = Place(store, session_id, poses, /*workers=*/1,
                                         KnownToBeCastAgain(session_id, poses), &counters_);
  if (!placed.ok()) return placed.status();
  std::shared_ptr<const octomap::OcTree> tree = placed->tree;
  Remember(session_id, std::move(placed).value());
  return tree;
}

StatusOr<SessionMaps::Placed> SessionMaps::PlaceAll(SessionStore& store,
                                                    const std::vector<SessionAt>& sessions,
                                                    int workers) {
  Placed trees;
  std::vector<const SessionAt*> missing;
  for (const SessionAt& s : sessions) {
    if (const SessionSubmap* cached = Cached(s.id, s.poses)) {
      trees[s.id] = cached->tree;
    } else {
      missing.push_back(&s);
    }
  }
  std::vector<std::optional<SessionSubmap>> placed(missing.size());
  std::vector<SessionMapCounters> counters(missing.size());
  std::vector<bool> cast_again(missing.size());
  for (size_t i = 0; i < missing.size(); ++i) {
    cast_again[i] = KnownToBeCastAgain(missing[i]->id, missing[i]->poses);
  }
  const int workers_each = missing.size() == 1 ? workers : 1;
  EXOMAP_RETURN_IF_ERROR(ParallelFor(missing.size(), workers, [&](size_t i) {
    StatusOr<SessionSubmap> submap =
        Place(store, missing[i]->id, missing[i]->poses, workers_each, cast_again[i], &counters[i]);
    if (!submap.ok()) return submap.status();
    placed[i] = std::move(submap).value();
    return Status::Ok();
  }));
  for (size_t i = 0; i < missing.size(); ++i) {
    Add(counters[i], counters_);
    trees[missing[i]->id] = placed[i]->tree;
    Remember(missing[i]->id, std::move(*placed[i]));
  }
  return trees;
}

bool SessionMaps::KnownToBeCastAgain(const std::string& session_id,
                                     const std::map<int64_t, Pose>& poses) const {
  if (options_.moved != MovedSessionMaps::kCast) return false;
  auto cached = cache_.find(session_id);
  return cached != cache_.end() && cached->second.placed.poses != poses;
}

StatusOr<SessionSubmap> SessionMaps::Place(SessionStore& store, const std::string& session_id,
                                           const std::map<int64_t, Pose>& poses, int workers,
                                           bool cast_again, SessionMapCounters* counters) const {
  if (options_.always_cast_rays || cast_again) {
    return BuildAndStore(store, session_id, poses, workers, counters);
  }
  StatusOr<SessionSubmap> stored = StoredOrBuilt(store, session_id, poses, workers, counters);
  if (!stored.ok()) return stored.status();
  if (stored->poses == poses) return stored;
  if (options_.moved == MovedSessionMaps::kCast) {
    return BuildAndStore(store, session_id, poses, workers, counters);
  }
  const auto correction = change::EstimatePiecewiseCorrection(
      stored->poses, poses, options_.vertices_per_piece, options_.bend_tolerance.lever_arm);
  if (correction && correction->identity) return stored;
  if (correction && correction->worst_residual <= options_.bend_tolerance.distance) {
    const Stopwatch watch;
    SessionSubmap placed;
    placed.poses = poses;
    placed.tree = change::WarpOctree(*stored->tree, *correction);
    ++counters->resampled;
    counters->seconds_resample += watch.Seconds();
    return placed;
  }
  spdlog::info(
      "session {} bent by {:.3f} m since its submap was cast (tolerance {:.3f} m): "
      "casting its rays again",
      session_id, correction ? correction->worst_residual : -1.0, options_.bend_tolerance.distance);
  return BuildAndStore(store, session_id, poses, workers, counters);
}

StatusOr<SessionSubmap> SessionMaps::StoredOrBuilt(SessionStore& store,
                                                   const std::string& session_id,
                                                   const std::map<int64_t, Pose>& poses,
                                                   int workers,
                                                   SessionMapCounters* counters) const {
  const Stopwatch watch;
  StatusOr<std::string> bytes = store.GetSubmap(session_id);
  if (bytes.status().code() == StatusCode::kNotFound) {
    return BuildAndStore(store, session_id, poses, workers, counters);
  }
  if (!bytes.ok()) return bytes.status();
  StatusOr<SessionSubmap> submap = DeserializeSubmap(*bytes);
  ++counters->loaded;
  counters->seconds_load += watch.Seconds();
  if (!submap.ok()) {
    spdlog::warn("the stored submap of session {} is unreadable ({}); casting its rays again",
                 session_id, submap.status().message());
    return BuildAndStore(store, session_id, poses, workers, counters);
  }
  return submap;
}

StatusOr<SessionSubmap> SessionMaps::BuildAndStore(SessionStore& store,
                                                   const std::string& session_id,
                                                   const std::map<int64_t, Pose>& poses,
                                                   int workers,
                                                   SessionMapCounters* counters) const {
  const Stopwatch watch;
  StatusOr<SessionSubmap> built =
      BuildSessionSubmap(store, session_id, poses, options_.build, workers);
  if (!built.ok()) return built.status();
  EXOMAP_RETURN_IF_ERROR(store.PutSubmap(session_id, SerializeSubmap(*built)));
  ++counters->built;
  counters->seconds_build += watch.Seconds();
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
