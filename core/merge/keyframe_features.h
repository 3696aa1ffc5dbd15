#pragma once
// Per-keyframe derived data, computed once after upload and kept as blobs: ORB features
// (place recognition), SIFT features (registration) and, given a vocabulary, the BoW vector.
// Also training the vocabulary from stored ORB blobs (the "first uploads" path).

#include <functional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/merge/merge_stage.h"
#include "core/recognition/orb_features.h"
#include "core/recognition/vocabulary.h"
#include "core/recognition/vocabulary_training.h"
#include "core/registration/features.h"
#include "core/store/session_store.h"

namespace exomap::core::merge {

// Reports progress of a long stage: which one and the fraction done in [0, 1].
using ProgressCallback = std::function<void(MergeStage stage, double fraction)>;

// How keyframe features are extracted.
struct FeatureOptions {
  recognition::OrbOptions orb;
  registration::SiftOptions sift;
  // Keyframes processed at once (0: one per core). The features do not depend on it.
  int workers = 0;
};

// What ComputeKeyframeFeatures did.
struct FeatureStats {
  int keyframes = 0;      // vertices visited
  int without_color = 0;  // vertices with no colour blob (nothing to extract)
  int orb_computed = 0, orb_present = 0;
  int sift_computed = 0, sift_present = 0;
  int bow_computed = 0, bow_present = 0;
  double seconds = 0;
};

// One keyframe's ORB and SIFT features, serialized as they are stored (kOrbFeatures,
// kSiftFeatures). They depend on the colour image and the options only, so they can be
// extracted as soon as a keyframe arrives, before any vocabulary exists.
struct KeyframeFeatureBlobs {
  std::string orb;
  std::string sift;
};

// Decodes a colour image (PNG or JPEG bytes) and extracts both features, exactly as
// ComputeKeyframeFeatures would; errors start with `what` (e.g. "vertex 12").
StatusOr<KeyframeFeatureBlobs> ExtractFeatureBlobs(const std::string& color_image,
                                                   const FeatureOptions& options,
                                                   const std::string& what);

// Stores a keyframe's extracted features, so that ComputeKeyframeFeatures keeps them.
Status PutFeatureBlobs(SessionStore& store, const std::string& session_id, int64_t vertex_id,
                       const KeyframeFeatureBlobs& blobs);

// For each vertex of the session: stores kOrbFeatures and kSiftFeatures from the colour
// blob and, when `vocabulary` is given, kBowVector. Blobs already stored are kept as they
// are (idempotent); each worker loads one keyframe's images at a time. Errors name the vertex
// (the first failing vertex in id order, however many workers).
StatusOr<FeatureStats> ComputeKeyframeFeatures(SessionStore& store, const std::string& session_id,
                                               const recognition::Vocabulary* vocabulary,
                                               const FeatureOptions& options = {},
                                               const ProgressCallback& progress = nullptr);

// Trains a vocabulary from the stored ORB blobs of the listed sessions (in the given order,
// vertices ascending): the same stored data and options give the same vocabulary.
// FailedPrecondition when a keyframe with a colour image has no ORB blob yet.
StatusOr<recognition::Vocabulary> TrainVocabularyFromSessions(
    SessionStore& store, const std::vector<std::string>& session_ids,
    const recognition::VocabularyTrainingOptions& options);

}  // namespace exomap::core::merge
