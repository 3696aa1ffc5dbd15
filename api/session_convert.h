#pragma once
// The one place where exomap.v1 messages and core's session model meet. Used by the daemon
// and by the client library, so both sides convert the same way.

#include <string>

#include "core/common/status.h"
#include "core/merge/merge_stage.h"
#include "core/session/session.h"
#include "core/store/session_store.h"
#include "exomap/v1/session.pb.h"
#include "exomap/v1/session_service.pb.h"

namespace exomap::api {

// core -> proto. Total: every core value has a proto form.
void ToProto(const core::Pose& in, v1::Pose* out);
void ToProto(const core::CameraCalibration& in, v1::CameraCalibration* out);
void ToProto(const core::Vertex& in, v1::Vertex* out);
void ToProto(const core::Edge& in, v1::Edge* out);
void ToProto(const core::SessionHeader& in, v1::SessionHeader* out);
void ToProto(const core::Keyframe& in, v1::Keyframe* out);
void ToProto(const core::SessionSummary& in, v1::SessionSummary* out);

// proto -> core. Fails with kInvalidArgument when the message cannot be represented
// (a missing pose, an information matrix without 36 values, an unset edge kind, a cloud
// whose byte length is not a multiple of 12). Values are not range-checked here; that is
// core::ValidateSessionHeader's job.
core::Pose FromProto(const v1::Pose& in);  // the quaternion is kept as sent
core::StatusOr<core::CameraCalibration> FromProto(const v1::CameraCalibration& in);
core::StatusOr<core::SessionHeader> FromProto(const v1::SessionHeader& in);
core::StatusOr<core::Keyframe> FromProto(const v1::Keyframe& in);
core::StatusOr<core::SessionSummary> FromProto(const v1::SessionSummary& in);

// Edge kind and session state names across the boundary.
v1::EdgeKind ToProto(core::EdgeKind kind);
v1::SessionState ToProto(core::SessionState state);
core::SessionState FromProto(v1::SessionState state);

// Merge stages across the boundary; an unset or unknown value reads as kQueued.
v1::MergeStage ToProto(core::merge::MergeStage stage);
core::merge::MergeStage FromProto(v1::MergeStage stage);

}  // namespace exomap::api
