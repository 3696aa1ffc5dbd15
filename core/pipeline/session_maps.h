#pragma once
// Session octrees at the poses a map version gives them, without casting rays again when a
// merge only moved or bent a session: each session's submap is built from its rays once and
// stored (SessionStore::PutSubmap); asked for other poses, it is resampled through the
// piecewise-rigid correction between the two (core/change/submap_placement.h: a rigid
// correction for every few consecutive vertices) when every piece's correction explains its
// vertices within a tolerance, and built again from its rays (and stored again) otherwise. Placed
// octrees are kept in a least-recently-used cache bounded in bytes. Not thread-safe: the merge
// worker owns it.

#include <cstdint>
#include <list>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/change/change_detection.h"
#include "core/pipeline/session_submap.h"
#include "core/store/session_store.h"

namespace exomap::core::pipeline {

// How the octree of a session a merge moved is made at its new poses.
enum class MovedSessionMaps {
  // Its rays are cast again (on every worker): the octree a full replay casts, so the
  // lifelong map and the change reports are the full replay's. The default: a merge moves
  // at most the active window's sessions, so this costs a few sessions' casts, not the
  // history's.
  kCast,
  // Its stored submap is resampled through the piecewise-rigid correction when that
  // explains every piece within bend_tolerance, and cast again otherwise. Cheaper, but a
  // resampled surface lies up to half a voxel from where casting puts it, and change
  // detection reports some of those shifts as changes (docs/benchmarks.md, "Lifelong").
  kResample,
};

struct SessionMapsOptions {
  SubmapBuildOptions build;
  MovedSessionMaps moved = MovedSessionMaps::kCast;
  // kResample only: a moved session is resampled when each piece's rigid correction
  // explains the piece's vertices within this (translation + angle × lever arm), and
  // rebuilt from its rays otherwise. One voxel at the end of a 5 m ray.
  change::MoveTolerance bend_tolerance{0.05, 5.0};
  int vertices_per_piece = 5;         // consecutive vertices that move as one rigid piece
  int64_t cache_bytes = 256ll << 20;  // placed octrees kept in memory
  // Benchmark baseline only: always cast the rays again, never use a stored submap (the
  // cost before submaps existed).
  bool always_cast_rays = false;
};

// What the octrees asked for since the last TakeCounters.
struct SessionMapCounters {
  int cache_hits = 0;
  int resampled = 0;  // re-placed by a rigid correction (MovedSessionMaps::kResample)
  int built = 0;      // rays cast (first merge, moved, bent beyond the tolerance, baseline)
  int loaded = 0;     // stored submaps read
  double seconds_build = 0, seconds_resample = 0, seconds_load = 0;
};

// One session and the poses its octree is wanted at.
struct SessionAt {
  std::string id;
  std::map<int64_t, Pose> poses;
};

class SessionMaps {
 public:
  explicit SessionMaps(SessionMapsOptions options = {}) : options_(std::move(options)) {}

  // The octree of `session_id` at `poses` (T_map_base by vertex id). Stores the session's
  // submap when it had none or had to be rebuilt.
  StatusOr<std::shared_ptr<const octomap::OcTree>> At(SessionStore& store,
                                                      const std::string& session_id,
                                                      const std::map<int64_t, Pose>& poses);

  // The octrees of several sessions, placed at once on up to `workers` threads (0: every
  // core) as At would one after the other, by session id; the cache keeps them too while its
  // bound allows. A lone session's rays are cast on every worker, several sessions each on
  // one. The octrees do not depend on the number of workers.
  using Placed = std::map<std::string, std::shared_ptr<const octomap::OcTree>>;
  StatusOr<Placed> PlaceAll(SessionStore& store, const std::vector<SessionAt>& sessions,
                            int workers);

  // Counters since the last call, then zero.
  SessionMapCounters TakeCounters();

  int64_t cached_bytes() const { return cached_bytes_; }
  const SessionMapsOptions& options() const { return options_; }

 private:
  struct Entry {
    SessionSubmap placed;
    size_t bytes = 0;
    std::list<std::string>::iterator lru;
  };
  // The cached octree of the session at exactly these poses (marked used), or null.
  const SessionSubmap* Cached(const std::string& session_id, const std::map<int64_t, Pose>& poses);
  // The session's octree at `poses`, from its stored submap or its rays; touches no cache,
  // so several may run at once.
  // Whether the session's stored submap is known, without reading it, to be at other poses
  // than `poses` and to need casting again: with MovedSessionMaps::kCast every cached octree
  // is the stored submap, so a cached one at other poses means the stored one is too.
  bool KnownToBeCastAgain(const std::string& session_id,
                          const std::map<int64_t, Pose>& poses) const;
  // Rays are cast on up to `workers` threads; `cast_again` skips reading the stored submap.
  StatusOr<SessionSubmap> Place(SessionStore& store, const std::string& session_id,
                                const std::map<int64_t, Pose>& poses, int workers,
                                bool cast_again, SessionMapCounters* counters) const;
  // The stored submap, or one built from the rays at `poses` and stored.
  StatusOr<SessionSubmap> StoredOrBuilt(SessionStore& store, const std::string& session_id,
                                        const std::map<int64_t, Pose>& poses, int workers,
                                        SessionMapCounters* counters) const;
  StatusOr<SessionSubmap> BuildAndStore(SessionStore& store, const std::string& session_id,
                                        const std::map<int64_t, Pose>& poses, int workers,
                                        SessionMapCounters* counters) const;
  void Remember(const std::string& session_id, SessionSubmap placed);

  SessionMapsOptions options_;
  std::map<std::string, Entry> cache_;
  std::list<std::string> lru_;  // most recently used first
  int64_t cached_bytes_ = 0;
  SessionMapCounters counters_;
};

}  // namespace exomap::core::pipeline
