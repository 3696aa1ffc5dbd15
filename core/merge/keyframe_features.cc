#include "core/merge/keyframe_features.h"

#include <exception>
#include <mutex>
#include <opencv2/imgcodecs.hpp>

#include "core/common/parallel.h"
#include "core/common/stopwatch.h"
#include "core/recognition/bow_vector.h"

namespace exomap::core::merge {
namespace {

std::string VertexName(const std::string& session_id, int64_t vertex_id) {
  return "session " + session_id + " vertex " + std::to_string(vertex_id);
}

// True when the blob is stored; an error other than NotFound is returned in *error.
bool HasBlob(SessionStore& store, const std::string& id, int64_t v, BlobKind kind, Status* error) {
  auto blob = store.GetBlob(id, v, kind);
  if (blob.ok()) return true;
  if (blob.status().code() != StatusCode::kNotFound) *error = blob.status();
  return false;
}

StatusOr<cv::Mat> DecodeGrey(const std::string& bytes, const std::string& what) {
  try {
    cv::Mat buf(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
    cv::Mat img = cv::imdecode(buf, cv::IMREAD_GRAYSCALE);
    if (img.empty()) return InvalidArgument(what + ": colour image does not decode");
    return img;
  } catch (const std::exception& e) {
    return InvalidArgument(what + ": colour image does not decode: " + e.what());
  }
}

StatusOr<recognition::OrbFeatures> OrbOf(const cv::Mat& grey, const FeatureOptions& options,
                                         const std::string& what) {
  auto extracted = recognition::ExtractOrb(grey, options.orb);
  if (!extracted.ok()) {
    return Status(extracted.status().code(), what + ": " + extracted.status().message());
  }
  return extracted;
}

StatusOr<std::string> SiftBlobOf(const cv::Mat& grey, const FeatureOptions& options,
                                 const std::string& what) {
  auto sift = registration::ExtractSift(grey, options.sift);
  if (!sift.ok()) return Status(sift.status().code(), what + ": " + sift.status().message());
  return registration::SerializeFeatures(*sift);
}

// Computes and stores the missing blobs of one keyframe.
Status ProcessKeyframe(SessionStore& store, const std::string& id, int64_t v,
                       const recognition::Vocabulary* vocabulary, const FeatureOptions& options,
                       FeatureStats* stats) {
  const std::string what = VertexName(id, v);
  Status error;
  const bool has_orb = HasBlob(store, id, v, BlobKind::kOrbFeatures, &error);
  const bool has_sift = HasBlob(store, id, v, BlobKind::kSiftFeatures, &error);
  const bool has_bow = vocabulary && HasBlob(store, id, v, BlobKind::kBowVector, &error);
  EXOMAP_RETURN_IF_ERROR(error);
  stats->orb_present += has_orb;
  stats->sift_present += has_sift;
  stats->bow_present += has_bow;
  if (has_orb && has_sift && (has_bow || !vocabulary)) return Status::Ok();

  std::optional<recognition::OrbFeatures> orb;
  if (!has_orb || !has_sift) {
    auto color = store.GetBlob(id, v, BlobKind::kColor);
    if (!color.ok() && color.status().code() == StatusCode::kNotFound) {
      ++stats->without_color;
      return Status::Ok();
    }
    if (!color.ok()) return color.status();
    auto grey = DecodeGrey(**color, what);
    if (!grey.ok()) return grey.status();
    if (!has_orb) {
      auto extracted = OrbOf(*grey, options, what);
      if (!extracted.ok()) return extracted.status();
      EXOMAP_RETURN_IF_ERROR(store.PutBlob(id, v, BlobKind::kOrbFeatures,
                                           recognition::SerializeOrbFeatures(*extracted)));
      orb = std::move(*extracted);
      ++stats->orb_computed;
    }
    if (!has_sift) {
      auto sift = SiftBlobOf(*grey, options, what);
      if (!sift.ok()) return sift.status();
      EXOMAP_RETURN_IF_ERROR(store.PutBlob(id, v, BlobKind::kSiftFeatures, *sift));
      ++stats->sift_computed;
    }
  }
  if (vocabulary && !has_bow) {
    if (!orb) {
      auto blob = store.GetBlob(id, v, BlobKind::kOrbFeatures);
      if (!blob.ok()) return blob.status();
      auto parsed = recognition::DeserializeOrbFeatures(**blob);
      if (!parsed.ok())
        return Status(parsed.status().code(), what + ": " + parsed.status().message());
      orb = std::move(*parsed);
    }
    auto bow = vocabulary->Transform(orb->descriptors);
    if (!bow.ok()) return Status(bow.status().code(), what + ": " + bow.status().message());
    EXOMAP_RETURN_IF_ERROR(
        store.PutBlob(id, v, BlobKind::kBowVector, recognition::SerializeBowVector(*bow)));
    ++stats->bow_computed;
  }
  return Status::Ok();
}

FeatureStats Sum(const std::vector<FeatureStats>& parts) {
  FeatureStats sum;
  for (const FeatureStats& s : parts) {
    ++sum.keyframes;
    sum.without_color += s.without_color;
    sum.orb_computed += s.orb_computed;
    sum.orb_present += s.orb_present;
    sum.sift_computed += s.sift_computed;
    sum.sift_present += s.sift_present;
    sum.bow_computed += s.bow_computed;
    sum.bow_present += s.bow_present;
  }
  return sum;
}

}  // namespace

StatusOr<KeyframeFeatureBlobs> ExtractFeatureBlobs(const std::string& color_image,
                                                   const FeatureOptions& options,
                                                   const std::string& what) {
  auto grey = DecodeGrey(color_image, what);
  if (!grey.ok()) return grey.status();
  auto orb = OrbOf(*grey, options, what);
  if (!orb.ok()) return orb.status();
  auto sift = SiftBlobOf(*grey, options, what);
  if (!sift.ok()) return sift.status();
  return KeyframeFeatureBlobs{recognition::SerializeOrbFeatures(*orb), std::move(*sift)};
}

Status PutFeatureBlobs(SessionStore& store, const std::string& session_id, int64_t vertex_id,
                       const KeyframeFeatureBlobs& blobs) {
  EXOMAP_RETURN_IF_ERROR(store.PutBlob(session_id, vertex_id, BlobKind::kOrbFeatures, blobs.orb));
  return store.PutBlob(session_id, vertex_id, BlobKind::kSiftFeatures, blobs.sift);
}

StatusOr<FeatureStats> ComputeKeyframeFeatures(SessionStore& store, const std::string& session_id,
                                               const recognition::Vocabulary* vocabulary,
                                               const FeatureOptions& options,
                                               const ProgressCallback& progress) {
  const Stopwatch watch;
  std::string why;
  if (!options.orb.IsValid(&why)) return InvalidArgument("ORB options: " + why);
  if (!options.sift.IsValid(&why)) return InvalidArgument("SIFT options: " + why);
  if (vocabulary && vocabulary->empty()) return InvalidArgument("the vocabulary has no words");
  auto header = store.GetSessionHeader(session_id);
  if (!header.ok()) return header.status();
  const size_t n = header->vertices.size();
  std::vector<FeatureStats> per_keyframe(n);
  std::mutex progress_mutex;
  size_t done = 0;
  EXOMAP_RETURN_IF_ERROR(ParallelFor(n, options.workers, [&](size_t i) {
    Status status = ProcessKeyframe(store, session_id, header->vertices[i].id, vocabulary,
                                    options, &per_keyframe[i]);
    std::lock_guard<std::mutex> lock(progress_mutex);
    ++done;
    if (progress) progress(MergeStage::kFeatures, static_cast<double>(done) / n);
    return status;
  }));
  FeatureStats stats = Sum(per_keyframe);
  stats.seconds = watch.Seconds();
  return stats;
}

StatusOr<recognition::Vocabulary> TrainVocabularyFromSessions(
    SessionStore& store, const std::vector<std::string>& session_ids,
    const recognition::VocabularyTrainingOptions& options) {
  std::vector<cv::Mat> descriptors;
  for (const std::string& id : session_ids) {
    auto header = store.GetSessionHeader(id);
    if (!header.ok()) return header.status();
    for (const Vertex& v : header->vertices) {
      auto blob = store.GetBlob(id, v.id, BlobKind::kOrbFeatures);
      if (!blob.ok() && blob.status().code() == StatusCode::kNotFound) {
        Status error;
        if (HasBlob(store, id, v.id, BlobKind::kColor, &error)) {
          return FailedPrecondition(VertexName(id, v.id) +
                                    " has no ORB features yet: run ComputeKeyframeFeatures first");
        }
        EXOMAP_RETURN_IF_ERROR(error);
        continue;
      }
      if (!blob.ok()) return blob.status();
      auto orb = recognition::DeserializeOrbFeatures(**blob);
      if (!orb.ok())
        return Status(orb.status().code(), VertexName(id, v.id) + ": " + orb.status().message());
      if (orb->descriptors.rows > 0) descriptors.push_back(orb->descriptors);
    }
  }
  if (descriptors.empty()) {
    return FailedPrecondition("no ORB descriptors in the listed sessions to train a vocabulary");
  }
  auto trained = recognition::TrainVocabulary(descriptors, options);
  if (!trained.ok()) return trained.status();
  return std::move(trained->vocabulary);
}

}  // namespace exomap::core::merge
