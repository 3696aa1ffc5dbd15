#pragma once
// The map-version interface core/ declares and storage/ implements: every merge commits a
// new version of the map; `head` names the version queries use
// (docs/architecture.md, "Data model").

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/merge/map_state.h"
#include "core/session/session.h"

namespace exomap::core {

// The map-level blob holding the place-recognition vocabulary (Vocabulary::Serialize).
inline constexpr char kVocabularyBlob[] = "vocabulary";

// Names of the blobs a map version holds (MapStore version blobs).
inline constexpr char kLifelongOctreeBlob[] = "lifelong_octree";  // OctoMap .ot, log-odds kept
inline constexpr char kRemovedOctreeBlob[] = "removed_octree";    // this merge's O_r (.ot)
inline constexpr char kAddedOctreeBlob[] = "added_octree";        // this merge's O_a (.ot)
inline constexpr char kElevationBlob[] = "elevation_map";         // terrain::SerializeElevationMap
inline constexpr char kRoadmapBlob[] = "roadmap";                 // planning::Roadmap::Serialize
// The lifelong map folded over the sessions no merge moves any more, and which they are
// (core/pipeline/map_layers.h).
inline constexpr char kSettledOctreeBlob[] = "settled_octree";     // OctoMap .ot, log-odds kept
inline constexpr char kSettledSessionsBlob[] = "settled_sessions"; // "EXSS": pose digest, ids

// One committed map version, without its poses.
struct MapVersionInfo {
  int64_t version = 0;
  int64_t parent = 0;          // the head this version was merged on (0: the empty map)
  std::string merged_session;  // the session whose merge made this version
  int64_t created_at_ms = 0;
  int64_t session_count = 0;   // sessions in the map at this version
  int64_t vertex_count = 0;
  bool is_head = false;
  bool active = false;  // on head's line (head or one of its ancestors); false: abandoned
  std::vector<std::string> blob_names;  // the version blobs it holds, sorted
};

// What a rollback did.
struct RollbackResult {
  int64_t previous_head = 0;
  int64_t head = 0;
  std::vector<std::string> rolled_back_sessions;  // now kRolledBack, in merge order
};

// A keyframe's recomputed BoW blob, for ReplaceVocabulary.
struct KeyframeBowBlob {
  std::string session_id;
  int64_t vertex_id = 0;
  std::string bytes;  // recognition::SerializeBowVector
};

class MapStore {
 public:
  virtual ~MapStore() = default;

  // Returns the head version's state (poses, sessions, inter-session edges, disconnected);
  // an empty MapState with version 0 when nothing was merged yet.
  virtual StatusOr<MapState> LoadHead() = 0;

  // Returns the state of one committed version, or kNotFound.
  virtual StatusOr<MapState> LoadVersion(int64_t version) = 0;

  // In one transaction: stores `state` as version state.version (must be NextVersionNumber();
  // its parent is the current head), with the named version `blobs` (e.g.
  // kLifelongOctreeBlob), makes it head, and sets the merged session's state and reason.
  // Nothing changes on error.
  virtual Status CommitVersion(const MapState& state, const std::string& merged_session,
                               SessionState merged_session_state, const std::string& reason,
                               const std::map<std::string, std::string>& blobs = {}) = 0;

  // The number the next commit must use: one more than the last number handed out (above
  // the head after a rollback; deleted versions' numbers are never reused), 1 at first.
  virtual StatusOr<int64_t> NextVersionNumber() = 0;

  // A named blob of one version, verified against its SHA-256; kNotFound when the version
  // or the blob is absent (versions merged before the blob existed have none).
  virtual StatusOr<std::string> GetVersionBlob(int64_t version, const std::string& name) = 0;

  // In one transaction: makes `to_version` (head or an ancestor of it; 0 = the empty map)
  // head, and marks every session of the old head that `to_version` lacks kRolledBack
  // with reason "rolled back to version N". Nothing is deleted. Rolling back to the head is
  // a no-op. kNotFound for an unknown version; kFailedPrecondition for a version off
  // head's line (abandoned by an earlier rollback).
  virtual StatusOr<RollbackResult> Rollback(int64_t to_version) = 0;

  // All committed versions in order (abandoned ones included, marked not active).
  virtual StatusOr<std::vector<MapVersionInfo>> ListVersions() = 0;

  // In one transaction: stores map blob `name` (the vocabulary) and replaces the kBowVector
  // blob of every listed keyframe, so no reader ever sees BoW vectors of one vocabulary
  // with another. Nothing changes on error (kNotFound naming a keyframe that is not stored).
  virtual Status ReplaceVocabulary(const std::string& name, const std::string& vocabulary,
                                   const std::vector<KeyframeBowBlob>& bows) = 0;

  // A named map-level blob (e.g. "vocabulary"); kNotFound when absent.
  virtual StatusOr<std::string> GetMapBlob(const std::string& name) = 0;

  // Stores or replaces a named map-level blob (checksummed like keyframe blobs).
  virtual Status PutMapBlob(const std::string& name, const std::string& bytes) = 0;
};

}  // namespace exomap::core
