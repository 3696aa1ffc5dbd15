// MergePipeline's administrative actions: reloading the head (at start and after a
// rollback) and retraining the vocabulary. The daemon runs both between merges.

#include <spdlog/spdlog.h>

#include <chrono>

#include "core/pipeline/merge_pipeline.h"
#include "core/recognition/bow_vector.h"
#include "core/recognition/orb_features.h"

namespace exomap::core::pipeline {
namespace {

// Appends the recomputed BoW blob of every keyframe of `session_id` that has ORB features.
Status RecomputeSessionBows(SessionStore& store, const std::string& session_id,
                            const recognition::Vocabulary& vocabulary,
                            std::vector<KeyframeBowBlob>* out) {
  StatusOr<SessionHeader> header = store.GetSessionHeader(session_id);
  if (!header.ok()) return header.status();
  for (const Vertex& v : header->vertices) {
    auto blob = store.GetBlob(session_id, v.id, BlobKind::kOrbFeatures);
    if (blob.status().code() == StatusCode::kNotFound) continue;  // never extracted
    if (!blob.ok()) return blob.status();
    const std::string what = "session " + session_id + " vertex " + std::to_string(v.id);
    auto orb = recognition::DeserializeOrbFeatures(**blob);
    if (!orb.ok()) return Status(orb.status().code(), what + ": " + orb.status().message());
    auto bow = vocabulary.Transform(orb->descriptors);
    if (!bow.ok()) return Status(bow.status().code(), what + ": " + bow.status().message());
    out->push_back({session_id, v.id, recognition::SerializeBowVector(*bow)});
  }
  return Status::Ok();
}

// BoW blobs of every stored session's keyframes under `vocabulary`, in upload order.
StatusOr<std::vector<KeyframeBowBlob>> RecomputeAllBows(SessionStore& store,
                                                        const recognition::Vocabulary& vocabulary) {
  std::vector<KeyframeBowBlob> bows;
  std::string token;
  do {
    StatusOr<SessionPage> page = store.ListSessions(1000, token);
    if (!page.ok()) return page.status();
    for (const SessionSummary& s : page->sessions) {
      EXOMAP_RETURN_IF_ERROR(RecomputeSessionBows(store, s.id, vocabulary, &bows));
    }
    token = page->next_page_token;
  } while (!token.empty());
  return bows;
}

}  // namespace

void MergePipeline::ReloadLayers() {
  StatusOr<MapLayers> loaded = LoadLayers(*maps_, *store_, head_, layers_.options());
  if (!loaded.ok()) {
    spdlog::error("cannot load the layers of map version {} ({}); the next merge rebuilds them",
                  head_.version, loaded.status().message());
    MapLayers none;
    none.version = head_.version;
    layers_.Reset(std::move(none));
    return;
  }
  layers_.Reset(std::move(loaded).value());
}

Status MergePipeline::ReloadHead() {
  StatusOr<MapState> head = maps_->LoadHead();
  if (!head.ok()) return head.status();
  StatusOr<std::string> blob = maps_->GetMapBlob(kVocabularyBlob);
  if (blob.status().code() == StatusCode::kNotFound) {
    if (!head->sessions.empty()) {
      return FailedPrecondition("the store holds map version " + std::to_string(head->version) +
                                " but no vocabulary; the store is inconsistent");
    }
    head_ = std::move(head).value();
    merger_ = merge::MapMerger();
    has_vocabulary_ = false;  // nothing merged yet: the first upload trains the vocabulary
    ReloadLayers();
    return Status::Ok();
  }
  if (!blob.ok()) return blob.status();
  StatusOr<recognition::Vocabulary> vocabulary = recognition::Vocabulary::Deserialize(*blob);
  if (!vocabulary.ok()) return vocabulary.status();
  head_ = std::move(head).value();
  EXOMAP_RETURN_IF_ERROR(merger_.Rebuild(*store_, head_, *vocabulary));
  has_vocabulary_ = true;
  spdlog::info("map version {}: {} sessions, {} keyframes indexed", head_.version,
               head_.sessions.size(), merger_.indexed_keyframes());
  ReloadLayers();
  return Status::Ok();
}

StatusOr<RetrainResult> MergePipeline::RetrainVocabulary() {
  const auto start = std::chrono::steady_clock::now();
  if (head_.sessions.empty()) {
    return FailedPrecondition(
        "nothing is merged yet: the first upload trains the vocabulary; retrain after merges");
  }
  recognition::VocabularyTrainingOptions training;  // the options the first upload uses
  StatusOr<recognition::Vocabulary> vocabulary =
      merge::TrainVocabularyFromSessions(*store_, head_.sessions, training);
  if (!vocabulary.ok()) return vocabulary.status();
  StatusOr<std::vector<KeyframeBowBlob>> bows = RecomputeAllBows(*store_, *vocabulary);
  if (!bows.ok()) return bows.status();
  // Vectors and vocabulary in one transaction: a crash before it commits leaves the old
  // pair, after it the new pair; never a mix.
  EXOMAP_RETURN_IF_ERROR(maps_->ReplaceVocabulary(kVocabularyBlob, vocabulary->Serialize(), *bows));
  Status rebuilt = merger_.Rebuild(*store_, head_, *vocabulary);
  if (!rebuilt.ok()) {
    return Status(rebuilt.code(),
                  "the new vocabulary is stored but the keyframe index "
                  "could not be rebuilt (restart exomapd): " +
                      rebuilt.message());
  }
  has_vocabulary_ = true;
  RetrainResult result;
  result.words = vocabulary->num_words();
  result.training_sessions = static_cast<int64_t>(head_.sessions.size());
  result.keyframes_reindexed = static_cast<int64_t>(bows->size());
  result.keyframes_indexed = static_cast<int64_t>(merger_.indexed_keyframes());
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  spdlog::info(
      "retrained the vocabulary: {} words from {} sessions, {} keyframes re-indexed "
      "in {:.2f} s",
      result.words, result.training_sessions, result.keyframes_reindexed, result.seconds);
  return result;
}

}  // namespace exomap::core::pipeline
