#pragma once
// Session octrees at the poses a map version gives them, without casting rays again when a
// merge only moved a session: each session's submap is built from its rays once and stored
// (SessionStore::PutSubmap); asked for other poses, it is resampled through the rigid
// correction between the two (core/change/submap_placement.h) when that correction explains
// every vertex within a tolerance, and built again from its rays (and stored again) when
// the merge bent the session further. Placed octrees are kept in a least-recently-used cache
// bounded in bytes. Not thread-safe: the merge worker owns it.

#include <cstdint>
#include <list>
#include <map>
#include <memory>
#include <string>

#include "core/change/change_detection.h"
#include "core/pipeline/session_submap.h"
#include "core/store/session_store.h"

namespace exomap::core::pipeline {

struct SessionMapsOptions {
  SubmapBuildOptions build;
  // A moved session is resampled when one rigid correction explains every vertex within
  // this (translation + angle × lever arm), and rebuilt from its rays otherwise. One voxel.
  change::MoveTolerance bend_tolerance{0.05, 5.0};
  int64_t cache_bytes = 256ll << 20;  // placed octrees kept in memory
  // Benchmark baseline only: always cast the rays again, never resample (the cost before
  // submaps existed).
  bool always_cast_rays = false;
};

// What the octrees asked for since the last TakeCounters.
struct SessionMapCounters {
  int cache_hits = 0;
  int resampled = 0;       // re-placed by a rigid correction
  int built = 0;           // rays cast (first merge, bent beyond the tolerance, baseline)
  int loaded = 0;          // stored submaps read
  double seconds_build = 0, seconds_resample = 0, seconds_load = 0;
};

class SessionMaps {
 public:
  explicit SessionMaps(SessionMapsOptions options = {}) : options_(std::move(options)) {}

  // The octree of `session_id` at `poses` (T_map_base by vertex id). Stores the session's
  // submap when it had none or had to be rebuilt.
  StatusOr<std::shared_ptr<const octomap::OcTree>> At(SessionStore& store,
                                                      const std::string& session_id,
                                                      const std::map<int64_t, Pose>& poses);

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
  // The stored submap, or one built from the rays at `poses` and stored.
  StatusOr<SessionSubmap> StoredOrBuilt(SessionStore& store, const std::string& session_id,
                                        const std::map<int64_t, Pose>& poses);
  StatusOr<SessionSubmap> BuildAndStore(SessionStore& store, const std::string& session_id,
                                        const std::map<int64_t, Pose>& poses);
  void Remember(const std::string& session_id, SessionSubmap placed);

  SessionMapsOptions options_;
  std::map<std::string, Entry> cache_;
  std::list<std::string> lru_;  // most recently used first
  int64_t cached_bytes_ = 0;
  SessionMapCounters counters_;
};

}  // namespace exomap::core::pipeline
