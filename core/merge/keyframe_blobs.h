#pragma once
// Loading a stored keyframe's blobs: its BoW vector for recognition, its SIFT features and its
// depth in metres for registration. Shared by the merge and by localization against the map.

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/recognition/bow_vector.h"
#include "core/registration/camera.h"
#include "core/registration/features.h"
#include "core/store/session_store.h"

namespace exomap::core::merge {

// A keyframe's stored BoW vector (what a merge indexes by Commit, and what recognition
// queries with).
struct PendingKeyframe {
  int64_t vertex_id = 0;
  double timestamp = 0;
  recognition::BowVector bow;
};

// The stored BoW vectors of a session's vertices in vertex order. Vertices without one are
// skipped and counted in `without_bow` (may be null); FailedPrecondition when a keyframe has
// a colour image but no BoW vector (its features were never computed).
StatusOr<std::vector<PendingKeyframe>> LoadBowVectors(SessionStore& store,
                                                      const SessionHeader& header,
                                                      int* without_bow);

// The vertex's stored SIFT features; NotFound when it has none, DataLoss for a bad blob
// (the message names the session and vertex).
StatusOr<registration::ImageFeatures> LoadSiftFeatures(SessionStore& store,
                                                       const std::string& session_id,
                                                       int64_t vertex_id);

// The vertex's stored depth image as CV_32F metres (0 = unknown); NotFound when it has none,
// InvalidArgument when it does not decode.
StatusOr<cv::Mat> LoadDepthMetres(SessionStore& store, const std::string& session_id,
                                  int64_t vertex_id, double depth_scale);

// A stored keyframe ready to register against.
struct RegistrationKeyframe {
  std::string session_id;
  int64_t vertex_id = 0;
  registration::ImageFeatures features;
  cv::Mat depth;  // CV_32F metres
  registration::PinholeCamera camera;
};

// Loads a keyframe's SIFT features and depth; false (not an error) when either blob is
// missing.
StatusOr<bool> LoadRegistrationKeyframe(SessionStore& store, const std::string& session_id,
                                        int64_t vertex_id, const CameraCalibration& camera,
                                        RegistrationKeyframe* out);

}  // namespace exomap::core::merge
