#pragma once
// The map-version interface core/ declares and storage/ implements: every merge commits a
// new version of the map; `head` names the version queries use (DESIGN.md, "map_version").

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/merge/map_state.h"
#include "core/session/session.h"

namespace exomap::core {

// Names of the blobs a map version holds (MapStore version blobs).
inline constexpr char kLifelongOctreeBlob[] = "lifelong_octree";  // OctoMap .ot, log-odds kept
inline constexpr char kRemovedOctreeBlob[] = "removed_octree";    // this merge's O_r (.ot)
inline constexpr char kAddedOctreeBlob[] = "added_octree";        // this merge's O_a (.ot)
inline constexpr char kElevationBlob[] = "elevation_map";         // terrain::SerializeElevationMap
inline constexpr char kRoadmapBlob[] = "roadmap";                 // planning::Roadmap::Serialize

// One committed map version, without its poses.
struct MapVersionInfo {
  int64_t version = 0;
  std::string merged_session;  // the session whose merge made this version
  int64_t created_at_ms = 0;
  int64_t session_count = 0;   // sessions in the map at this version
  int64_t vertex_count = 0;
  bool is_head = false;
};

class MapStore {
 public:
  virtual ~MapStore() = default;

  // Returns the head version's state (poses, sessions, inter-session edges, disconnected);
  // an empty MapState with version 0 when nothing was merged yet.
  virtual StatusOr<MapState> LoadHead() = 0;

  // Returns the state of one committed version, or kNotFound.
  virtual StatusOr<MapState> LoadVersion(int64_t version) = 0;

  // In one transaction: stores `state` as version state.version (must be head + 1), makes it
  // head, and sets the merged session's state and reason. Nothing changes on error.
  virtual Status CommitVersion(const MapState& state, const std::string& merged_session,
                               SessionState merged_session_state, const std::string& reason) = 0;

  // All committed versions in order.
  virtual StatusOr<std::vector<MapVersionInfo>> ListVersions() = 0;

  // A named map-level blob (e.g. "vocabulary"); kNotFound when absent.
  virtual StatusOr<std::string> GetMapBlob(const std::string& name) = 0;

  // Stores or replaces a named map-level blob (checksummed like keyframe blobs).
  virtual Status PutMapBlob(const std::string& name, const std::string& bytes) = 0;
};

}  // namespace exomap::core
