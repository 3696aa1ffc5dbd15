#include "api/localization_convert.h"

#include <cmath>
#include <exception>
#include <opencv2/imgcodecs.hpp>

#include "api/session_convert.h"

namespace exomap::api {
namespace {

using core::localization::LocalizeFailure;

core::StatusOr<cv::Mat> DecodeGrey(const std::string& png, const std::string& what) {
  cv::Mat grey;
  try {
    cv::Mat buffer(1, static_cast<int>(png.size()), CV_8UC1, const_cast<char*>(png.data()));
    grey = cv::imdecode(buffer, cv::IMREAD_GRAYSCALE);
  } catch (const std::exception& e) {
    return core::InvalidArgument(what + ": colour image does not decode (" + e.what() + ")");
  }
  if (grey.empty() || grey.type() != CV_8UC1) {
    return core::InvalidArgument(what + ": colour image does not decode");
  }
  return grey;
}

void CovarianceToProto(const core::Matrix6d& c, google::protobuf::RepeatedField<double>* out) {
  for (int i = 0; i < 36; ++i) out->Add(c(i / 6, i % 6));
}

core::Matrix6d CovarianceFromProto(const google::protobuf::RepeatedField<double>& in) {
  core::Matrix6d c = core::Matrix6d::Zero();
  if (in.size() == 36) {
    for (int i = 0; i < 36; ++i) c(i / 6, i % 6) = in.Get(i);
  }
  return c;
}

v1::LocalizationFailure ToProto(LocalizeFailure failure) {
  switch (failure) {
    case LocalizeFailure::kNone:
      return v1::LOCALIZATION_FAILURE_NONE;
    case LocalizeFailure::kNoPlaceCandidate:
      return v1::LOCALIZATION_FAILURE_NO_PLACE_CANDIDATE;
    case LocalizeFailure::kTooFewInliers:
      return v1::LOCALIZATION_FAILURE_TOO_FEW_INLIERS;
    case LocalizeFailure::kAmbiguous:
      return v1::LOCALIZATION_FAILURE_AMBIGUOUS;
  }
  return v1::LOCALIZATION_FAILURE_NONE;
}

LocalizeFailure FromProto(v1::LocalizationFailure failure) {
  switch (failure) {
    case v1::LOCALIZATION_FAILURE_NO_PLACE_CANDIDATE:
      return LocalizeFailure::kNoPlaceCandidate;
    case v1::LOCALIZATION_FAILURE_TOO_FEW_INLIERS:
      return LocalizeFailure::kTooFewInliers;
    case v1::LOCALIZATION_FAILURE_AMBIGUOUS:
      return LocalizeFailure::kAmbiguous;
    default:
      return LocalizeFailure::kNone;
  }
}

}  // namespace

core::StatusOr<core::localization::QueryKeyframe> FromProto(const v1::QueryKeyframe& in,
                                                           const core::CameraCalibration& camera,
                                                           int index, bool need_odometry,
                                                           const core::UploadLimits& limits) {
  const std::string what = "keyframe " + std::to_string(index);
  EXOMAP_RETURN_IF_ERROR(core::ValidateQueryImageHeaders(in.color_image(), in.depth_image(),
                                                         in.right_image(), camera, limits, what));
  if (need_odometry && !in.has_t_odom_base()) {
    return core::InvalidArgument(what + ": t_odom_base is required (several keyframes are "
                                 "placed relative to each other by their odometry poses)");
  }
  core::localization::QueryKeyframe out;
  auto grey = DecodeGrey(in.color_image(), what);
  if (!grey.ok()) return grey.status();
  out.grey = std::move(*grey);
  out.camera = camera;
  if (in.has_t_odom_base()) {
    const core::Pose pose = FromProto(in.t_odom_base());
    const double norm = pose.rotation.norm();
    if (!pose.translation.allFinite() || !std::isfinite(norm) || std::abs(norm - 1.0) > 1e-3) {
      return core::InvalidArgument(what + ": t_odom_base must be finite with a unit quaternion");
    }
    core::Pose unit = pose;
    unit.rotation.normalize();
    out.T_odom_base = unit.ToIsometry();
  }
  return out;
}

core::StatusOr<std::vector<core::localization::QueryKeyframe>> FromProto(
    const v1::LocalizeRequest& in, int max_keyframes, const core::UploadLimits& limits) {
  if (in.keyframes_size() == 0) return core::InvalidArgument("the request holds no keyframe");
  if (in.keyframes_size() > max_keyframes) {
    return core::ResourceExhausted(
        "the request holds " + std::to_string(in.keyframes_size()) + " keyframes; at most " +
        std::to_string(max_keyframes) +
        " are localized at once (send fewer, or stream them with TrackSession)");
  }
  if (!in.has_camera()) return core::InvalidArgument("the request has no camera");
  auto camera = FromProto(in.camera());
  if (!camera.ok()) return camera.status();
  EXOMAP_RETURN_IF_ERROR(core::ValidateCalibration(*camera, limits));
  std::vector<core::localization::QueryKeyframe> out;
  const bool several = in.keyframes_size() > 1;
  for (int i = 0; i < in.keyframes_size(); ++i) {
    auto keyframe = FromProto(in.keyframes(i), *camera, i, several, limits);
    if (!keyframe.ok()) return keyframe.status();
    out.push_back(std::move(*keyframe));
  }
  return out;
}

void ToProto(const core::localization::Localization& in, int64_t version,
             v1::LocalizeResponse* out) {
  out->set_status(in.localized() ? v1::LOCALIZATION_STATUS_LOCALIZED
                                 : v1::LOCALIZATION_STATUS_NOT_LOCALIZED);
  out->set_failure(ToProto(in.failure));
  out->set_reason(in.reason);
  out->set_version(version);
  out->set_candidates(in.candidates);
  if (!in.localized()) return;
  ToProto(core::Pose::FromIsometry(in.T_map_base), out->mutable_pose());
  CovarianceToProto(in.covariance, out->mutable_covariance());
  ToProto(core::Pose::FromIsometry(in.T_map_odom), out->mutable_t_map_odom());
  CovarianceToProto(in.odom_covariance, out->mutable_t_map_odom_covariance());
  out->set_inliers(in.inliers);
  if (!in.matches.empty()) out->set_session_id(in.matches.front().session_id);
  for (const core::localization::KeyframeMatch& m : in.matches) {
    v1::KeyframeMatch* match = out->add_matches();
    match->set_query_index(m.query_index);
    match->set_session_id(m.session_id);
    match->set_vertex_id(m.vertex_id);
    match->set_inliers(m.inliers);
  }
}

core::localization::Localization FromProto(const v1::LocalizeResponse& in, int64_t* version) {
  core::localization::Localization out;
  *version = in.version();
  out.failure = in.status() == v1::LOCALIZATION_STATUS_LOCALIZED
                    ? LocalizeFailure::kNone
                    : FromProto(in.failure());
  if (in.status() != v1::LOCALIZATION_STATUS_LOCALIZED &&
      out.failure == LocalizeFailure::kNone) {
    out.failure = LocalizeFailure::kTooFewInliers;  // an answer that does not say why
  }
  out.reason = in.reason();
  out.candidates = in.candidates();
  if (!out.localized()) return out;
  out.T_map_base = FromProto(in.pose()).ToIsometry();
  out.covariance = CovarianceFromProto(in.covariance());
  out.T_map_odom = FromProto(in.t_map_odom()).ToIsometry();
  out.odom_covariance = CovarianceFromProto(in.t_map_odom_covariance());
  out.inliers = in.inliers();
  for (const v1::KeyframeMatch& m : in.matches()) {
    out.matches.push_back({m.query_index(), m.session_id(), m.vertex_id(), m.inliers()});
  }
  return out;
}

void ToProto(const LocalizeKeyframe& in, v1::QueryKeyframe* out) {
  out->set_color_image(in.color_png);
  if (!in.depth_png.empty()) out->set_depth_image(in.depth_png);
  if (!in.right_png.empty()) out->set_right_image(in.right_png);
  if (in.T_odom_base) ToProto(*in.T_odom_base, out->mutable_t_odom_base());
  out->set_timestamp(in.timestamp);
}

}  // namespace exomap::api
