#pragma once
// One merge, as the merge queue's worker runs it: marks the session merging, lets the core
// pipeline merge it (core::pipeline::MergePipeline decides everything), commits the new map
// version in one transaction or records the rejection, publishes progress on the board and
// the new head on the map view.

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/pipeline/merge_pipeline.h"
#include "core/store/map_store.h"
#include "core/store/session_store.h"
#include "server/map_view.h"
#include "server/merge_queue.h"

namespace exomap::server {

using core::pipeline::RetrainResult;

// How a commit that failed for a cause that may pass (the store busy with another writer,
// the disk full) is tried again before the session is rejected: once after each wait.
struct CommitRetry {
  std::vector<double> waits_seconds = {0.5, 2.0, 5.0};
};

class MergeJob {
 public:
  // Loads the head map state, the stored vocabulary and the head's layers
  // (MergePipeline::Create).
  static core::StatusOr<std::unique_ptr<MergeJob>> Create(
      core::SessionStore* store, core::MapStore* maps, const core::merge::MergeOptions& options,
      const core::pipeline::MapLayerOptions& layer_options = {});

  // Merges one stored session and records the outcome in the store: a new map version and
  // state merged or disconnected, or state rejected with the reason (errors and exceptions
  // of the merge included). Sessions whose merge already ended are left alone. Returns
  // early, the session back in state received to be merged at the next start, when
  // `cancelled` is set between stages.
  void Run(const std::string& session_id, ProgressBoard& board, const std::atomic<bool>& cancelled);

  // Reloads the head from the store (after a rollback). Call on the merge worker
  // (MergeQueue::RunExclusive).
  core::Status ReloadHead() { return pipeline_->ReloadHead(); }

  // Retrains the vocabulary (MergePipeline::RetrainVocabulary). Call on the merge worker.
  core::StatusOr<RetrainResult> RetrainVocabulary() { return pipeline_->RetrainVocabulary(); }

  // After each accepted merge, rejected sessions that walked the same places are put back to
  // received and handed to `requeue` (RetryOptions; core decides which). Without a call to
  // this, nothing is retried automatically.
  void set_retries(const core::pipeline::RetryOptions& options,
                   std::function<void(const std::string&)> requeue) {
    retry_options_ = options;
    requeue_ = std::move(requeue);
  }

  // Replaces the default CommitRetry (tests use no waits).
  void set_commit_retry(CommitRetry retry) { commit_retry_ = std::move(retry); }

  // Where each committed merge publishes its snapshot (and rollback reloads land); may stay
  // null (tests of the job alone).
  void set_map_view(MapView* view) { map_view_ = view; }

  // Publishes the head and its layers on the map view (when there is one) with an event of
  // `kind` (kLoaded, kMerged, kRolledBack). Call on the merge worker or before it runs.
  void PublishHead(core::merge::MapEventKind kind, const std::string& session_id,
                   std::vector<core::planning::Region> changed_regions);

  // The head state merges build on (the worker's copy).
  const core::MapState& head() const { return pipeline_->head(); }

 private:
  MergeJob(core::SessionStore* store, core::MapStore* maps,
           std::unique_ptr<core::pipeline::MergePipeline> pipeline)
      : store_(store), maps_(maps), pipeline_(std::move(pipeline)) {}

  // Run's body; exceptions escaping it reject the session.
  void RunMerge(const std::string& session_id, ProgressBoard& board,
                const std::atomic<bool>& cancelled);
  // A merge stopped by a shutdown: the session goes back to received, merged at the next
  // start (a session left merging is one whose merge crashed exomapd; see
  // SqliteStore::RecoverInterruptedMerges).
  void LeaveForNextStart(const std::string& session_id);
  // Records a refused merge: state rejected with the reason (and whether a later walk of the
  // same places may help), and a final progress event.
  void Reject(const std::string& session_id, const std::string& reason, ProgressBoard& board,
              bool retry_may_help = false);
  // Puts back to received and requeues the rejected sessions core picks after `merged_session`
  // merged (MergePipeline::SessionsToRetry).
  void RetrySessionsNear(const std::string& merged_session);
  // Commits an accepted outcome and makes it the head, trying again (CommitRetry) while the
  // store fails for a cause that may pass; false (after rejecting) on failure. A session
  // rejected for such a cause is marked as one a retry may help.
  bool Commit(const std::string& session_id, core::pipeline::MergeOutcome& outcome,
              ProgressBoard& board, double* seconds);

  core::SessionStore* store_;
  core::MapStore* maps_;
  std::unique_ptr<core::pipeline::MergePipeline> pipeline_;
  MapView* map_view_ = nullptr;
  core::pipeline::RetryOptions retry_options_;
  std::function<void(const std::string&)> requeue_;
  CommitRetry commit_retry_;
};

}  // namespace exomap::server
