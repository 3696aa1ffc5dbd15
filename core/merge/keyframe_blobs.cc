#include "core/merge/keyframe_blobs.h"

#include <exception>
#include <opencv2/imgcodecs.hpp>

#include "core/registration/stereo_depth.h"

namespace exomap::core::merge {

namespace {

std::string VertexName(const std::string& session_id, int64_t vertex_id) {
  return "session " + session_id + " vertex " + std::to_string(vertex_id);
}

}  // namespace

StatusOr<registration::ImageFeatures> LoadSiftFeatures(SessionStore& store,
                                                       const std::string& session_id,
                                                       int64_t vertex_id) {
  auto blob = store.GetBlob(session_id, vertex_id, BlobKind::kSiftFeatures);
  if (!blob.ok()) return blob.status();
  auto features = registration::DeserializeFeatures(**blob);
  if (!features.ok()) {
    return Status(features.status().code(),
                  VertexName(session_id, vertex_id) + " SIFT blob: " + features.status().message());
  }
  return features;
}

StatusOr<cv::Mat> LoadDepthMetres(SessionStore& store, const std::string& session_id,
                                  int64_t vertex_id, double depth_scale) {
  auto blob = store.GetBlob(session_id, vertex_id, BlobKind::kDepth);
  if (!blob.ok()) return blob.status();
  const std::string what = VertexName(session_id, vertex_id);
  cv::Mat depth16;
  try {
    const std::string& bytes = **blob;
    cv::Mat buf(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
    depth16 = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
  } catch (const std::exception& e) {
    return InvalidArgument(what + ": depth image does not decode: " + e.what());
  }
  if (depth16.empty()) return InvalidArgument(what + ": depth image does not decode");
  return registration::DepthFromUint16(depth16, depth_scale);
}

StatusOr<bool> LoadRegistrationKeyframe(SessionStore& store, const std::string& session_id,
                                        int64_t vertex_id, const CameraCalibration& camera,
                                        RegistrationKeyframe* out) {
  auto sift = LoadSiftFeatures(store, session_id, vertex_id);
  if (!sift.ok() && sift.status().code() == StatusCode::kNotFound) return false;
  if (!sift.ok()) return sift.status();
  auto depth = LoadDepthMetres(store, session_id, vertex_id, camera.depth_scale);
  if (!depth.ok() && depth.status().code() == StatusCode::kNotFound) return false;
  if (!depth.ok()) return depth.status();
  out->session_id = session_id;
  out->vertex_id = vertex_id;
  out->features = std::move(*sift);
  out->depth = std::move(*depth);
  out->camera = registration::PinholeCamera::FromCalibration(camera);
  return true;
}

StatusOr<std::vector<PendingKeyframe>> LoadBowVectors(SessionStore& store,
                                                      const SessionHeader& header,
                                                      int* without_bow) {
  std::vector<PendingKeyframe> out;
  for (const Vertex& v : header.vertices) {
    auto blob = store.GetBlob(header.id, v.id, BlobKind::kBowVector);
    if (!blob.ok() && blob.status().code() == StatusCode::kNotFound) {
      auto color = store.GetBlob(header.id, v.id, BlobKind::kColor);
      if (color.ok()) {
        return FailedPrecondition("session " + header.id + " vertex " + std::to_string(v.id) +
                                  " has an image but no BoW vector: compute its features first");
      }
      if (color.status().code() != StatusCode::kNotFound) return color.status();
      if (without_bow) ++*without_bow;
      continue;
    }
    if (!blob.ok()) return blob.status();
    auto bow = recognition::DeserializeBowVector(**blob);
    if (!bow.ok()) {
      return Status(bow.status().code(), "session " + header.id + " vertex " +
                                             std::to_string(v.id) + ": " + bow.status().message());
    }
    out.push_back({v.id, v.timestamp, std::move(*bow)});
  }
  return out;
}

}  // namespace exomap::core::merge
