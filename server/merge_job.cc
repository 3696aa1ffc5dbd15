#include "server/merge_job.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <exception>
#include <thread>

#include "core/common/stopwatch.h"
#include "server/client_text.h"
#include "server/snapshot_loader.h"

namespace exomap::server {
namespace {

using core::SessionState;
namespace merge = core::merge;
namespace pipeline = core::pipeline;

using merge::MergeStage;

// Whether a failed store call may succeed when tried again: the database busy with another
// writer, or the disk full.
bool MayPass(const core::Status& status) {
  return status.code() == core::StatusCode::kUnavailable ||
         status.code() == core::StatusCode::kResourceExhausted;
}

MergeProgress Event(const std::string& id, MergeStage stage, double fraction) {
  MergeProgress e;
  e.session_id = id;
  e.stage = stage;
  e.fraction = fraction;
  e.state = SessionState::kMerging;
  return e;
}

// One line a merge: what the layer update did and how long each stage took, with the
// features computed before the merge and the commit around it.
void LogLayerUpdate(int64_t version, const pipeline::LayerUpdateReport& r, int64_t cached_bytes,
                    double seconds_features, double seconds_commit) {
  spdlog::info(
      "map layers of version {}: {} removed / {} added voxels, {} sessions folded{}{}, "
      "octree {:.2f} s, settle {:.2f} s, change {:.2f} s, terrain {:.2f} s, roadmap {:.2f} s ({}), "
      "features {:.2f} s, commit {:.2f} s; session octrees: {} cached, {} resampled, {} built "
      "from rays, cache {:.0f} MB",
      version, r.removed_voxels, r.added_voxels, r.sessions_folded,
      r.replayed ? " (active sessions moved: re-folded)" : "",
      r.settled_rebuilt ? " (settled part folded again)" : "", r.seconds_octree, r.seconds_settle,
      r.seconds_change, r.seconds_terrain, r.seconds_roadmap,
      r.roadmap_repaired ? "repaired" : "built", seconds_features, seconds_commit,
      r.octrees.cache_hits, r.octrees.resampled, r.octrees.built, cached_bytes / 1e6);
}

// "too_few_matches 310, too_few_inliers 80": why registrations failed, for the log.
std::string FailureCounts(const std::map<std::string, int>& failures) {
  std::string out;
  for (const auto& [name, count] : failures) {
    if (!out.empty()) out += ", ";
    out += name + " " + std::to_string(count);
  }
  return out.empty() ? "no failures" : out;
}

bool MergeEnded(SessionState s) {
  return s == SessionState::kMerged || s == SessionState::kDisconnected ||
         s == SessionState::kRejected || s == SessionState::kRolledBack;
}

}  // namespace

core::StatusOr<std::unique_ptr<MergeJob>> MergeJob::Create(
    core::SessionStore* store, core::MapStore* maps, const merge::MergeOptions& options,
    const pipeline::MapLayerOptions& layer_options) {
  core::StatusOr<std::unique_ptr<pipeline::MergePipeline>> created =
      pipeline::MergePipeline::Create(store, maps, options, layer_options);
  if (!created.ok()) return created.status();
  return std::unique_ptr<MergeJob>(new MergeJob(store, maps, std::move(created).value()));
}

void MergeJob::Reject(const std::string& session_id, const std::string& reason,
                      ProgressBoard& board, bool retry_may_help) {
  spdlog::warn("session {} rejected: {}", session_id, BoundedMessage(reason));
  core::Status stored = store_->RecordRejection(session_id, reason, retry_may_help);
  if (!stored.ok())
    spdlog::error("cannot record rejection of {}: {}", session_id, stored.message());
  MergeProgress done = Event(session_id, MergeStage::kDone, 1);
  done.state = SessionState::kRejected;
  done.reason = reason;
  done.done = true;
  board.Publish(done);
}

void MergeJob::LeaveForNextStart(const std::string& session_id) {
  core::Status s = store_->SetSessionState(session_id, SessionState::kReceived, "");
  if (!s.ok()) {
    spdlog::error("merge of {} stopped, but it stays merging: {}", session_id, s.message());
  }
}

void MergeJob::PublishHead(core::merge::MapEventKind kind, const std::string& session_id,
                           std::vector<core::planning::Region> changed_regions) {
  if (map_view_ == nullptr) return;
  MapEvent event;
  event.version = pipeline_->head().version;
  event.kind = kind;
  event.session_id = session_id;
  event.changed_regions = std::move(changed_regions);
  map_view_->Publish(MakeSnapshot(pipeline_->head(), pipeline_->head_layers(),
                                  pipeline_->LocalizationIndexOfHead()),
                     std::move(event));
}

bool MergeJob::Commit(const std::string& session_id, pipeline::MergeOutcome& outcome,
                      ProgressBoard& board, double* seconds) {
  const core::Stopwatch watch;
  const merge::MergeResult& result = outcome.result;
  const std::map<std::string, std::string> blobs = pipeline::LayerBlobs(outcome.layers);
  auto commit = [&] {
    return maps_->CommitVersion(result.state, session_id, result.session_state,
                                result.session_reason, blobs);
  };
  core::Status committed = commit();
  size_t attempts = 1;
  for (double wait : commit_retry_.waits_seconds) {
    if (committed.ok() || !MayPass(committed)) break;
    spdlog::warn("session {}: commit failed ({}); trying again in {:.1f} s", session_id,
                 committed.message(), wait);
    std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    committed = commit();
    ++attempts;
  }
  if (!committed.ok()) {
    const bool may_pass = MayPass(committed);
    Reject(session_id,
           may_pass ? fmt::format("cannot commit after {} attempts, for a cause that may pass "
                                  "(free disk space, or stop the other writer, then remerge): {}",
                                  attempts, committed.message())
                    : "cannot commit: " + committed.message(),
           board, may_pass);
    return false;
  }
  *seconds = watch.Seconds();
  for (const std::string& linked : result.linked_sessions) {
    core::Status s = store_->SetSessionState(linked, SessionState::kMerged, "");
    if (!s.ok()) spdlog::error("cannot mark {} merged: {}", linked, s.message());
  }
  return true;
}

void MergeJob::RetrySessionsNear(const std::string& merged_session) {
  if (!requeue_ || retry_options_.max_automatic_retries == 0) return;
  core::StatusOr<std::vector<core::SessionSummary>> waiting =
      store_->ListSessionsToRetry(retry_options_.max_automatic_retries);
  if (!waiting.ok()) {
    spdlog::error("cannot list rejected sessions to retry: {}", waiting.status().message());
    return;
  }
  if (waiting->empty()) return;
  std::map<std::string, int64_t> retries_used;
  for (const core::SessionSummary& s : *waiting) retries_used[s.id] = s.automatic_retries;
  for (const pipeline::RetryDecision& retry :
       pipeline_->SessionsToRetry(*waiting, merged_session, retry_options_)) {
    const std::string reason = fmt::format(
        "automatic retry {} of {}: session {} merged, and {} of this session's keyframes "
        "look like its places",
        retries_used[retry.session_id] + 1, retry_options_.max_automatic_retries,
        merged_session, retry.shared_keyframes);
    if (core::Status s = store_->StartAutomaticRetry(retry.session_id, reason); !s.ok()) {
      spdlog::warn("session {} not retried: {}", retry.session_id, s.message());
      continue;
    }
    spdlog::info("session {}: {}", retry.session_id, reason);
    requeue_(retry.session_id);
  }
}

void MergeJob::Run(const std::string& session_id, ProgressBoard& board,
                   const std::atomic<bool>& cancelled) {
  try {
    RunMerge(session_id, board, cancelled);
  } catch (const std::exception& e) {  // the pipeline catches its own; this is the rest
    const std::string reason = std::string("internal error during the merge: ") + e.what();
    core::StatusOr<core::SessionSummary> now = store_->GetSessionSummary(session_id);
    if (now.ok() && now->state == SessionState::kMerging) return Reject(session_id, reason, board);
    spdlog::error("session {}: {} (after its outcome was recorded)", session_id, reason);
  }
}

void MergeJob::RunMerge(const std::string& session_id, ProgressBoard& board,
                        const std::atomic<bool>& cancelled) {
  core::StatusOr<core::SessionSummary> summary = store_->GetSessionSummary(session_id);
  if (!summary.ok()) {
    spdlog::warn("merge of {} skipped: {}", session_id, summary.status().message());
    return;  // deleted while queued
  }
  if (MergeEnded(summary->state)) return;
  if (core::Status s = store_->SetSessionState(session_id, SessionState::kMerging, ""); !s.ok()) {
    spdlog::error("merge of {} not started: {}", session_id, s.message());
    return;
  }
  auto publish = [&](MergeStage stage, double fraction) {
    MergeProgress e = Event(session_id, stage, fraction);
    if (stage == MergeStage::kFeatures)
      e.keyframes_done = static_cast<int64_t>(fraction * summary->keyframe_count);
    board.Publish(e);
  };
  std::optional<pipeline::MergeOutcome> outcome = pipeline_->Merge(session_id, publish, cancelled);
  if (!outcome) return LeaveForNextStart(session_id);
  if (outcome->rejected)
    return Reject(session_id, *outcome->rejected, board, outcome->retry_may_help);

  publish(MergeStage::kCommit, 0);
  double seconds_commit = 0;
  if (!Commit(session_id, *outcome, board, &seconds_commit)) return;
  const merge::MergeDiagnostics d = outcome->result.diagnostics;
  const core::SessionState state = outcome->result.session_state;
  const std::string reason = outcome->result.session_reason;
  const pipeline::LayerUpdateReport layer_report = outcome->layer_report;
  const double seconds_features = outcome->seconds_features;
  if (core::Status s = pipeline_->Accept(std::move(*outcome)); !s.ok()) {
    spdlog::error("keyframe index not updated for {}: {}", session_id, s.message());
  }
  const int64_t version = pipeline_->head().version;
  PublishHead(core::merge::MapEventKind::kMerged, session_id, layer_report.changed_regions);
  LogLayerUpdate(version, layer_report, pipeline_->cached_layer_bytes(), seconds_features,
                 seconds_commit);
  spdlog::info(
      "session {} {} into map version {}: {} keyframes, {} candidates, {}/{} registrations "
      "accepted ({}), {} inter-session edges, registration {:.2f} s, loops {:.2f} s, "
      "optimisation {:.3f} s, total {:.2f} s; map frame's anchor moved {:.4f} m, first session "
      "{:.4f} m",
      session_id, core::SessionStateName(state), version, d.keyframes, d.candidates_queried,
      d.registrations_accepted, d.registrations_attempted, FailureCounts(d.registration_failures),
      d.edges_added, d.seconds.registration, d.seconds.loop_registration, d.seconds.pose_graph,
      d.seconds.total, d.anchor_shift_m, d.map_frame_shift_m);
  MergeProgress done = Event(session_id, MergeStage::kDone, 1);
  done.state = state;
  done.reason = reason;
  done.keyframes_done = d.keyframes;
  done.candidates = d.candidates_queried;
  done.inter_session_edges = d.edges_added;
  done.map_version = version;
  done.done = true;
  board.Publish(done);
  RetrySessionsNear(session_id);
}

}  // namespace exomap::server
