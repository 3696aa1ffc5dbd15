#pragma once
// The whole merge of one stored session, as core decides it: keyframe features, the
// vocabulary (trained from the first upload when the store has none), recognition,
// registration and optimisation, then the map layers of the new version. Holds what merges
// build on between merges: the head map state, the merger's keyframe index and the layer
// builder. The daemon schedules merges, commits the outcome in one transaction and then
// hands it back (Accept); nothing here knows of RPCs or of how the store is kept.

#include <atomic>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "core/localization/localizer.h"
#include "core/merge/keyframe_features.h"
#include "core/merge/map_merger.h"
#include "core/pipeline/map_layers.h"
#include "core/pipeline/merge_retries.h"
#include "core/store/map_store.h"
#include "core/store/session_store.h"

namespace exomap::core::pipeline {

// What one merge produced, not yet committed.
struct MergeOutcome {
  // Set when the merge was refused (the session should be recorded rejected with it);
  // empty when `result` and `layers` make the next version.
  std::optional<std::string> rejected;
  // With `rejected`: the merge was attempted and refused by its own checks (an implausible
  // move, a failed optimisation), so a later walk of the same places may let the session
  // merge (merge_retries.h); false for bad input and errors.
  bool retry_may_help = false;
  merge::MergeResult result;  // result.state.version is the number to commit under
  MapLayers layers;           // the new version's layers
  LayerUpdateReport layer_report;
  double seconds_features = 0;  // the merge's own feature step (BoW; ORB/SIFT if missing)
};

// What RetrainVocabulary did.
struct RetrainResult {
  int64_t words = 0;                // leaves of the new vocabulary
  int64_t training_sessions = 0;    // sessions on head's line whose ORB features trained it
  int64_t keyframes_reindexed = 0;  // stored keyframes whose BoW vector was recomputed
  int64_t keyframes_indexed = 0;    // keyframes in the merge index afterwards
  double seconds = 0;
};

class MergePipeline {
 public:
  // Loads the head map state, the stored vocabulary and the head's layers, and indexes every
  // merged keyframe from its stored BoW blob. Fails when the store is inconsistent (a map
  // without a vocabulary, a merged keyframe without BoW). The stores outlive the pipeline.
  static StatusOr<std::unique_ptr<MergePipeline>> Create(SessionStore* store, MapStore* maps,
                                                         const merge::MergeOptions& options,
                                                         const MapLayerOptions& layer_options);

  // Merges one stored session against the head: features, vocabulary, merge, layers. A
  // refusal, an error of any stage and an exception (an allocation failure on absurd input)
  // all come back as `rejected` with a reason a person can act on; the head is unchanged
  // either way. Returns nullopt, with nothing changed, when `cancelled` is set between
  // stages. The only store writes are the session's derived blobs and, on the first
  // upload, the vocabulary.
  std::optional<MergeOutcome> Merge(const std::string& session_id,
                                    const merge::ProgressCallback& progress,
                                    const std::atomic<bool>& cancelled);

  // Makes a committed outcome the head: indexes the session's keyframes, adopts its state
  // and layers. Call once the outcome's version is committed. An index error is returned
  // (the head is adopted anyway: the committed version is the truth).
  Status Accept(MergeOutcome outcome);

  // Reloads the head state, the vocabulary and the layers from the store, as Create does
  // (after a rollback).
  Status ReloadHead();

  // Trains a vocabulary from the ORB features of every session on head's line, recomputes
  // the BoW vector of every stored keyframe that has ORB features (rolled-back and rejected
  // sessions too, so a later remerge matches), stores vectors and vocabulary in one
  // transaction, and rebuilds the index. FailedPrecondition when nothing is merged.
  StatusOr<RetrainResult> RetrainVocabulary();

  // Of `rejected` (SessionStore::ListSessionsToRetry), those to merge again now that
  // `merged_session` is in the map: retry_may_help set, budget left, and enough keyframes
  // matched to it (RetryOptions). Reads only their BoW blobs, so the cost grows with the
  // sessions waiting for a retry, not with the map; a session whose blobs cannot be read is
  // left out (and logged). Call after Accept.
  std::vector<RetryDecision> SessionsToRetry(const std::vector<SessionSummary>& rejected,
                                             const std::string& merged_session,
                                             const RetryOptions& options) const;

  // What Localize searches at the head: the merger's vocabulary and keyframe index (shared,
  // not copied) and each indexed session's camera; null when nothing is indexed.
  std::shared_ptr<const localization::LocalizationIndex> LocalizationIndexOfHead();

  const MapState& head() const { return head_; }
  const MapLayers& head_layers() const { return layers_.head(); }
  int64_t cached_layer_bytes() const { return layers_.cached_bytes(); }

 private:
  MergePipeline(SessionStore* store, MapStore* maps, merge::MergeOptions options,
                MapLayerOptions layer_options)
      : store_(store),
        maps_(maps),
        options_(std::move(options)),
        layers_(std::move(layer_options)) {}

  // The stages of Merge; a returned error rejects the session with its message.
  StatusOr<std::optional<MergeOutcome>> RunStages(const std::string& session_id,
                                                  const merge::ProgressCallback& progress,
                                                  const std::atomic<bool>& cancelled);
  // Makes sure a vocabulary exists, training one from this session's ORB features if not.
  Status EnsureVocabulary(const std::string& session_id);
  // How many of a stored session's keyframes have a keyframe of `merged_session` among their
  // `candidates` best BoW matches at the head.
  StatusOr<int> KeyframesMatchedTo(const std::string& session_id,
                                   const std::string& merged_session, int candidates) const;
  // Loads the head version's layers; on error starts from none, so that the next merge
  // rebuilds them from every session.
  void ReloadLayers();

  SessionStore* store_;
  MapStore* maps_;
  merge::MergeOptions options_;
  MapState head_;
  merge::MapMerger merger_;
  bool has_vocabulary_ = false;
  MapLayerBuilder layers_;
  std::map<std::string, CameraCalibration> cameras_;  // of sessions seen by the index
};

}  // namespace exomap::core::pipeline
