#pragma once
// One merge, as the merge queue's worker runs it: features, vocabulary (trained from the
// first upload when the store has none), recognition, registration, optimisation, then the
// new map version committed in one transaction. Holds the in-memory keyframe index and the
// head map state between merges.

#include <atomic>
#include <map>
#include <memory>
#include <string>

#include "core/merge/map_merger.h"
#include "core/store/map_store.h"
#include "core/store/session_store.h"
#include "core/pipeline/map_layers.h"
#include "server/map_view.h"
#include "server/merge_queue.h"

namespace exomap::server {

// What RetrainVocabulary did.
struct RetrainResult {
  int64_t words = 0;                // leaves of the new vocabulary
  int64_t training_sessions = 0;    // sessions on head's line whose ORB features trained it
  int64_t keyframes_reindexed = 0;  // stored keyframes whose BoW vector was recomputed
  int64_t keyframes_indexed = 0;    // keyframes in the merge index afterwards
  double seconds = 0;
};

class MergeJob {
 public:
  // Loads the head map state and the stored vocabulary, and re-indexes every merged
  // keyframe from its stored BoW blob. Fails when the store is inconsistent (a map without
  // a vocabulary, a merged keyframe without BoW).
  static core::StatusOr<std::unique_ptr<MergeJob>> Create(
      core::SessionStore* store, core::MapStore* maps, const core::merge::MergeOptions& options,
      const core::pipeline::MapLayerOptions& layer_options = {});

  // Merges one stored session and records the outcome in the store: a new map version and
  // state merged or disconnected, or state rejected with the reason. Sessions whose merge
  // already ended are left alone. Returns early, leaving the session to be merged again at
  // the next start, when `cancelled` is set between stages.
  void Run(const std::string& session_id, ProgressBoard& board, const std::atomic<bool>& cancelled);

  // Reloads the head state and the stored vocabulary and rebuilds the keyframe index, as
  // Create does (after a rollback). Call on the merge worker (MergeQueue::RunExclusive).
  core::Status ReloadHead();

  // Trains a vocabulary from the ORB features of every session on head's line, recomputes
  // the BoW vector of every stored keyframe that has ORB features (rolled-back and rejected
  // sessions too, so a later remerge matches), stores vectors and vocabulary in one
  // transaction, and rebuilds the index. Call on the merge worker. FailedPrecondition when
  // nothing is merged.
  core::StatusOr<RetrainResult> RetrainVocabulary();

  // Where each committed merge publishes its snapshot (and rollback reloads land); may stay
  // null (tests of the job alone).
  void set_map_view(MapView* view) { map_view_ = view; }

  // Publishes the head and its layers on the map view (when there is one) with an event of
  // `kind` ("loaded", "merged", "rolled_back"). Call on the merge worker or before it runs.
  void PublishHead(const std::string& kind, const std::string& session_id,
                   std::vector<core::planning::Region> changed_regions);

  // The head state merges build on (the worker's copy).
  const core::MapState& head() const { return head_; }

 private:
  MergeJob(core::SessionStore* store, core::MapStore* maps, core::merge::MergeOptions options,
           core::pipeline::MapLayerOptions layer_options)
      : store_(store), maps_(maps), options_(std::move(options)), layers_(std::move(layer_options)) {}

  // Makes sure a vocabulary exists, training one from this session's ORB features if not.
  core::Status EnsureVocabulary(const std::string& session_id);
  // Records a refused merge: state rejected with the reason, and a final progress event.
  void Reject(const std::string& session_id, const std::string& reason, ProgressBoard& board);
  // What Localize searches at the head: the merger's vocabulary and keyframe index (shared,
  // not copied) and each indexed session's camera; null when nothing is indexed.
  std::shared_ptr<const core::localization::LocalizationIndex> LocalizationIndexOfHead();
  // Loads the head version's layers (octrees, elevation, roadmap) from the store; on error
  // logs it and starts from none, so the next merge rebuilds them from every session.
  void ReloadLayers();

  core::SessionStore* store_;
  core::MapStore* maps_;
  core::merge::MergeOptions options_;
  core::MapState head_;
  core::merge::MapMerger merger_;
  bool has_vocabulary_ = false;
  core::pipeline::MapLayerBuilder layers_;
  MapView* map_view_ = nullptr;
  std::map<std::string, core::CameraCalibration> cameras_;  // of sessions seen by the index
};

}  // namespace exomap::server
