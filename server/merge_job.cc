#include "server/merge_job.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "server/snapshot_loader.h"

namespace exomap::server {
namespace {

using core::SessionState;
namespace merge = core::merge;
namespace pipeline = core::pipeline;
namespace recognition = core::recognition;

MergeProgressEvent Event(const std::string& id, const std::string& stage, double fraction) {
  MergeProgressEvent e;
  e.session_id = id;
  e.stage = stage;
  e.fraction = fraction;
  e.state = SessionState::kMerging;
  return e;
}

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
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

bool MergeEnded(SessionState s) {
  return s == SessionState::kMerged || s == SessionState::kDisconnected ||
         s == SessionState::kRejected || s == SessionState::kRolledBack;
}

}  // namespace

core::StatusOr<std::unique_ptr<MergeJob>> MergeJob::Create(
    core::SessionStore* store, core::MapStore* maps, const merge::MergeOptions& options,
    const core::pipeline::MapLayerOptions& layer_options) {
  std::unique_ptr<MergeJob> job(new MergeJob(store, maps, options, layer_options));
  EXOMAP_RETURN_IF_ERROR(job->ReloadHead());  // server/merge_job_admin.cc
  return job;
}

core::Status MergeJob::EnsureVocabulary(const std::string& session_id) {
  if (has_vocabulary_) return core::Status::Ok();
  recognition::VocabularyTrainingOptions training;  // k = 10, L = 4, seeded
  core::StatusOr<recognition::Vocabulary> vocabulary =
      merge::TrainVocabularyFromSessions(*store_, {session_id}, training);
  if (!vocabulary.ok()) return vocabulary.status();
  EXOMAP_RETURN_IF_ERROR(maps_->PutMapBlob(core::kVocabularyBlob, vocabulary->Serialize()));
  EXOMAP_RETURN_IF_ERROR(merger_.Rebuild(*store_, head_, *vocabulary));
  has_vocabulary_ = true;
  spdlog::info("trained a vocabulary of {} words from session {}", vocabulary->num_words(),
               session_id);
  return core::Status::Ok();
}

void MergeJob::Reject(const std::string& session_id, const std::string& reason,
                      ProgressBoard& board) {
  spdlog::warn("session {} rejected: {}", session_id, reason);
  core::Status stored = store_->SetSessionState(session_id, SessionState::kRejected, reason);
  if (!stored.ok()) spdlog::error("cannot record rejection of {}: {}", session_id, stored.message());
  MergeProgressEvent done = Event(session_id, "done", 1);
  done.state = SessionState::kRejected;
  done.reason = reason;
  done.done = true;
  board.Publish(done);
}

void MergeJob::ReloadLayers() {
  core::StatusOr<pipeline::MapLayers> loaded =
      pipeline::LoadLayers(*maps_, *store_, head_, layers_.options());
  if (!loaded.ok()) {
    spdlog::error("cannot load the layers of map version {} ({}); the next merge rebuilds them",
                  head_.version, loaded.status().message());
    pipeline::MapLayers none;
    none.version = head_.version;
    layers_.Reset(std::move(none));
    return;
  }
  layers_.Reset(std::move(loaded).value());
}

void MergeJob::PublishHead(const std::string& kind, const std::string& session_id,
                           std::vector<core::planning::Region> changed_regions) {
  if (map_view_ == nullptr) return;
  MapEvent event;
  event.version = head_.version;
  event.kind = kind;
  event.session_id = session_id;
  event.changed_regions = std::move(changed_regions);
  map_view_->Publish(MakeSnapshot(head_, layers_.head(), LocalizationIndexOfHead()),
                     std::move(event));
}

std::shared_ptr<const core::localization::LocalizationIndex> MergeJob::LocalizationIndexOfHead() {
  auto index = std::make_shared<core::localization::LocalizationIndex>();
  index->vocabulary = merger_.shared_vocabulary();
  index->database = merger_.shared_database();
  index->sessions = merger_.indexed_sessions();
  for (const std::string& id : index->sessions) {
    auto known = cameras_.find(id);
    if (known == cameras_.end()) {
      core::StatusOr<core::SessionHeader> header = store_->GetSessionHeader(id);
      if (!header.ok()) {
        spdlog::warn("session {} left out of localization: {}", id, header.status().message());
        continue;
      }
      known = cameras_.emplace(id, header->camera).first;
    }
    index->cameras.insert(*known);
  }
  if (index->empty()) return nullptr;
  return index;
}

void MergeJob::Run(const std::string& session_id, ProgressBoard& board,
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
  auto publish = [&](const std::string& stage, double fraction) {
    MergeProgressEvent e = Event(session_id, stage, fraction);
    if (stage == "features") e.keyframes_done = static_cast<int64_t>(fraction * summary->keyframe_count);
    board.Publish(e);
  };

  publish("features", 0);
  const recognition::Vocabulary* vocabulary = has_vocabulary_ ? &merger_.vocabulary() : nullptr;
  auto features = merge::ComputeKeyframeFeatures(*store_, session_id, vocabulary,
                                                 options_.features, publish);
  if (!features.ok()) return Reject(session_id, features.status().message(), board);
  if (cancelled) return;
  if (core::Status s = EnsureVocabulary(session_id); !s.ok()) {
    return Reject(session_id, "cannot train a vocabulary: " + s.message(), board);
  }
  if (cancelled) return;

  core::StatusOr<merge::MergeResult> result =
      merger_.Merge(*store_, head_, session_id, options_, publish);
  if (!result.ok()) return Reject(session_id, result.status().message(), board);
  if (cancelled) return;
  const merge::MergeDiagnostics& d = result->diagnostics;
  if (!result->accepted) return Reject(session_id, result->reason, board);

  // After a rollback the next number is above head + 1 (numbers are never reused).
  core::StatusOr<int64_t> next_version = maps_->NextVersionNumber();
  if (!next_version.ok()) return Reject(session_id, "cannot commit: " + next_version.status().message(), board);
  result->state.version = *next_version;

  publish("change", 0);
  pipeline::LayerUpdateReport layer_report;
  core::StatusOr<pipeline::MapLayers> layers =
      layers_.Compute(*store_, head_, result->state, session_id, &layer_report);
  if (!layers.ok()) {
    return Reject(session_id, "cannot update the map's octree and terrain: " + layers.status().message(), board);
  }
  if (cancelled) return;

  publish("commit", 0);
  const Clock::time_point commit_start = Clock::now();
  core::Status committed = maps_->CommitVersion(result->state, session_id, result->session_state,
                                                result->session_reason, pipeline::LayerBlobs(*layers));
  if (!committed.ok()) return Reject(session_id, "cannot commit: " + committed.message(), board);
  const double seconds_commit = SecondsSince(commit_start);
  for (const std::string& linked : result->linked_sessions) {
    core::Status s = store_->SetSessionState(linked, SessionState::kMerged, "");
    if (!s.ok()) spdlog::error("cannot mark {} merged: {}", linked, s.message());
  }
  if (core::Status s = merger_.Commit(*result); !s.ok()) {
    spdlog::error("keyframe index not updated for {}: {}", session_id, s.message());
  }
  head_ = result->state;
  layers_.Accept(std::move(layers).value());
  PublishHead("merged", session_id, layer_report.changed_regions);
  LogLayerUpdate(head_.version, layer_report, layers_.cached_bytes(), features->seconds,
                 seconds_commit);
  spdlog::info(
      "session {} {} into map version {}: {} keyframes, {} candidates, {}/{} registrations "
      "accepted, {} inter-session edges, optimisation {:.3f} s, total {:.2f} s",
      session_id, core::SessionStateName(result->session_state), head_.version, d.keyframes,
      d.candidates_queried, d.registrations_accepted, d.registrations_attempted, d.edges_added,
      d.seconds.pose_graph, d.seconds.total);
  MergeProgressEvent done = Event(session_id, "done", 1);
  done.state = result->session_state;
  done.reason = result->session_reason;
  done.keyframes_done = d.keyframes;
  done.candidates = d.candidates_queried;
  done.inter_session_edges = d.edges_added;
  done.map_version = head_.version;
  done.done = true;
  board.Publish(done);
}

}  // namespace exomap::server
