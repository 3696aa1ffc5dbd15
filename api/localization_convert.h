#pragma once
// proto <-> core conversion of Localize and TrackSession, shared by the daemon and the
// client library.

#include <vector>

#include "api/localize_query.h"
#include "core/common/status.h"
#include "core/localization/localizer.h"
#include "core/session/session_validation.h"
#include "exomap/v1/localization.pb.h"

namespace exomap::api {

// Decodes and checks one query keyframe taken with `camera`: PNG images of the camera's size
// (checked from their headers), the colour image decoded as grey (the depth and right images
// are not used, so not decoded), and T_odom_base (required when `need_odometry`). Errors are InvalidArgument or ResourceExhausted naming
// keyframe `index`.
core::StatusOr<core::localization::QueryKeyframe> FromProto(const v1::QueryKeyframe& in,
                                                           const core::CameraCalibration& camera,
                                                           int index, bool need_odometry,
                                                           const core::UploadLimits& limits);

// Decodes a LocalizeRequest: the camera and every keyframe (odometry required when there are
// several). At most `max_keyframes` keyframes (ResourceExhausted, checked before decoding).
core::StatusOr<std::vector<core::localization::QueryKeyframe>> FromProto(
    const v1::LocalizeRequest& in, int max_keyframes, const core::UploadLimits& limits);

// A query keyframe as the client sends it (the PNGs as they are; decoded by the daemon).
void ToProto(const LocalizeKeyframe& in, v1::QueryKeyframe* out);

// The answer at map `version`.
void ToProto(const core::localization::Localization& in, int64_t version,
             v1::LocalizeResponse* out);

// The answer as core holds it (for the client library), and its map version.
core::localization::Localization FromProto(const v1::LocalizeResponse& in, int64_t* version);

}  // namespace exomap::api
