#include "core/pipeline/merge_pipeline.h"

#include <spdlog/spdlog.h>

#include <exception>
#include <new>

namespace exomap::core::pipeline {
namespace recognition = core::recognition;

StatusOr<std::unique_ptr<MergePipeline>> MergePipeline::Create(
    SessionStore* store, MapStore* maps, const merge::MergeOptions& options,
    const MapLayerOptions& layer_options) {
  std::unique_ptr<MergePipeline> pipeline(new MergePipeline(store, maps, options, layer_options));
  pipeline->layers_.set_settled_loader(
      [maps](int64_t version) { return LoadSettledOctree(*maps, version); });
  EXOMAP_RETURN_IF_ERROR(pipeline->ReloadHead());  // merge_pipeline_admin.cc
  return pipeline;
}

Status MergePipeline::EnsureVocabulary(const std::string& session_id) {
  if (has_vocabulary_) return Status::Ok();
  recognition::VocabularyTrainingOptions training;  // k = 10, L = 4, seeded
  StatusOr<recognition::Vocabulary> vocabulary =
      merge::TrainVocabularyFromSessions(*store_, {session_id}, training);
  if (!vocabulary.ok()) return vocabulary.status();
  EXOMAP_RETURN_IF_ERROR(maps_->PutMapBlob(kVocabularyBlob, vocabulary->Serialize()));
  EXOMAP_RETURN_IF_ERROR(merger_.Rebuild(*store_, head_, *vocabulary));
  has_vocabulary_ = true;
  spdlog::info("trained a vocabulary of {} words from session {}", vocabulary->num_words(),
               session_id);
  return Status::Ok();
}

std::optional<MergeOutcome> MergePipeline::Merge(const std::string& session_id,
                                                 const merge::ProgressCallback& progress,
                                                 const std::atomic<bool>& cancelled) {
  auto rejected = [](std::string reason) {
    MergeOutcome outcome;
    outcome.rejected = std::move(reason);
    return std::optional<MergeOutcome>(std::move(outcome));
  };
  try {
    StatusOr<std::optional<MergeOutcome>> outcome = RunStages(session_id, progress, cancelled);
    if (!outcome.ok()) return rejected(outcome.status().message());
    return std::move(outcome).value();
  } catch (const std::bad_alloc&) {
    return rejected(
        "the merge ran out of memory: the session is implausibly large or spread "
        "out (check its graph for a wrong edge)");
  } catch (const std::exception& e) {
    return rejected(std::string("internal error during the merge: ") + e.what());
  }
}

StatusOr<std::optional<MergeOutcome>> MergePipeline::RunStages(
    const std::string& session_id, const merge::ProgressCallback& progress,
    const std::atomic<bool>& cancelled) {
  const std::optional<MergeOutcome> stop;
  MergeOutcome outcome;
  if (progress) progress(merge::MergeStage::kFeatures, 0);
  const recognition::Vocabulary* vocabulary = has_vocabulary_ ? &merger_.vocabulary() : nullptr;
  StatusOr<merge::FeatureStats> features =
      merge::ComputeKeyframeFeatures(*store_, session_id, vocabulary, options_.features, progress);
  if (!features.ok()) return features.status();
  outcome.seconds_features = features->seconds;
  if (cancelled) return stop;
  if (Status s = EnsureVocabulary(session_id); !s.ok()) {
    return Status(s.code(), "cannot train a vocabulary: " + s.message());
  }
  if (cancelled) return stop;

  // The merger ends with kDone; here the layers still follow, and the daemon says kDone
  // once the version is committed, so a watcher never sees done followed by more stages.
  const merge::ProgressCallback merge_progress = [&progress](merge::MergeStage stage,
                                                             double fraction) {
    if (progress && stage != merge::MergeStage::kDone) progress(stage, fraction);
  };
  StatusOr<merge::MergeResult> result =
      merger_.Merge(*store_, head_, session_id, options_, merge_progress);
  if (!result.ok()) return result.status();
  if (cancelled) return stop;
  if (!result->accepted) {
    outcome.rejected = result->reason;
    outcome.retry_may_help = true;
    outcome.result = std::move(result).value();
    return std::optional<MergeOutcome>(std::move(outcome));
  }
  // After a rollback the next number is above head + 1 (numbers are never reused).
  StatusOr<int64_t> next_version = maps_->NextVersionNumber();
  if (!next_version.ok())
    return Status(next_version.status().code(),
                  "cannot commit: " + next_version.status().message());
  result->state.version = *next_version;

  if (progress) progress(merge::MergeStage::kChange, 0);
  StatusOr<MapLayers> layers =
      layers_.Compute(*store_, head_, result->state, session_id, &outcome.layer_report);
  if (!layers.ok()) {
    return Status(layers.status().code(),
                  "cannot update the map's octree and terrain: " + layers.status().message());
  }
  if (cancelled) return stop;
  outcome.result = std::move(result).value();
  outcome.layers = std::move(layers).value();
  return std::optional<MergeOutcome>(std::move(outcome));
}

Status MergePipeline::Accept(MergeOutcome outcome) {
  Status indexed = merger_.Commit(outcome.result);
  head_ = std::move(outcome.result.state);
  layers_.Accept(std::move(outcome.layers));
  return indexed;
}

std::shared_ptr<const localization::LocalizationIndex> MergePipeline::LocalizationIndexOfHead() {
  auto index = std::make_shared<localization::LocalizationIndex>();
  index->vocabulary = merger_.shared_vocabulary();
  index->database = merger_.shared_database();
  index->sessions = merger_.indexed_sessions();
  for (const std::string& id : index->sessions) {
    auto known = cameras_.find(id);
    if (known == cameras_.end()) {
      StatusOr<SessionHeader> header = store_->GetSessionHeader(id);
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

}  // namespace exomap::core::pipeline
