#include "api/session_convert.h"

#include <cstring>

namespace exomap::api {
namespace {

std::string CloudToBytes(const std::vector<Eigen::Vector3f>& cloud) {
  std::string bytes(cloud.size() * 3 * sizeof(float), '\0');
  char* dst = bytes.data();
  for (const Eigen::Vector3f& p : cloud) {
    std::memcpy(dst, p.data(), 3 * sizeof(float));  // x86-64 and arm64 are little-endian
    dst += 3 * sizeof(float);
  }
  return bytes;
}

}  // namespace

void ToProto(const core::Pose& in, v1::Pose* out) {
  out->set_tx(in.translation.x());
  out->set_ty(in.translation.y());
  out->set_tz(in.translation.z());
  out->set_qx(in.rotation.x());
  out->set_qy(in.rotation.y());
  out->set_qz(in.rotation.z());
  out->set_qw(in.rotation.w());
}

void ToProto(const core::CameraCalibration& in, v1::CameraCalibration* out) {
  out->set_width(in.width);
  out->set_height(in.height);
  out->set_fx(in.fx);
  out->set_fy(in.fy);
  out->set_cx(in.cx);
  out->set_cy(in.cy);
  out->set_depth_scale(in.depth_scale);
  ToProto(in.T_base_camera, out->mutable_t_base_camera());
  out->set_stereo_baseline(in.stereo_baseline);
}

void ToProto(const core::Vertex& in, v1::Vertex* out) {
  out->set_id(in.id);
  out->set_timestamp(in.timestamp);
  ToProto(in.T_m_b, out->mutable_t_m_b());
  out->set_label(in.label);
}

v1::EdgeKind ToProto(core::EdgeKind kind) {
  switch (kind) {
    case core::EdgeKind::kOdometry: return v1::EDGE_KIND_ODOMETRY;
    case core::EdgeKind::kLoop: return v1::EDGE_KIND_LOOP;
    case core::EdgeKind::kInterSession: return v1::EDGE_KIND_INTER_SESSION;
  }
  return v1::EDGE_KIND_UNSPECIFIED;
}

void ToProto(const core::Edge& in, v1::Edge* out) {
  out->set_from(in.from);
  out->set_to(in.to);
  ToProto(in.T_from_to, out->mutable_t_from_to());
  out->clear_information();
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) out->add_information(in.information(r, c));
  }
  out->set_kind(ToProto(in.kind));
}

void ToProto(const core::SessionHeader& in, v1::SessionHeader* out) {
  out->set_id(in.id);
  out->set_name(in.name);
  out->set_device(in.device);
  out->set_started_at_ms(in.started_at_ms);
  ToProto(in.camera, out->mutable_camera());
  out->clear_vertices();
  for (const core::Vertex& v : in.vertices) ToProto(v, out->add_vertices());
  out->clear_edges();
  for (const core::Edge& e : in.edges) ToProto(e, out->add_edges());
}

void ToProto(const core::Keyframe& in, v1::Keyframe* out) {
  out->set_vertex_id(in.vertex_id);
  out->set_color_png(in.color_png);
  out->set_depth_png(in.depth_png);
  out->set_right_png(in.right_png);
  out->set_cloud_xyz(CloudToBytes(in.cloud));
}

v1::SessionState ToProto(core::SessionState state) {
  switch (state) {
    case core::SessionState::kReceived: return v1::SESSION_STATE_RECEIVED;
    case core::SessionState::kMerging: return v1::SESSION_STATE_MERGING;
    case core::SessionState::kMerged: return v1::SESSION_STATE_MERGED;
    case core::SessionState::kRejected: return v1::SESSION_STATE_REJECTED;
    case core::SessionState::kRolledBack: return v1::SESSION_STATE_ROLLED_BACK;
    case core::SessionState::kDisconnected: return v1::SESSION_STATE_DISCONNECTED;
  }
  return v1::SESSION_STATE_UNSPECIFIED;
}

core::SessionState FromProto(v1::SessionState state) {
  switch (state) {
    case v1::SESSION_STATE_MERGING: return core::SessionState::kMerging;
    case v1::SESSION_STATE_MERGED: return core::SessionState::kMerged;
    case v1::SESSION_STATE_REJECTED: return core::SessionState::kRejected;
    case v1::SESSION_STATE_ROLLED_BACK: return core::SessionState::kRolledBack;
    case v1::SESSION_STATE_DISCONNECTED: return core::SessionState::kDisconnected;
    default: return core::SessionState::kReceived;
  }
}

v1::MergeStage ToProto(core::merge::MergeStage stage) {
  using core::merge::MergeStage;
  switch (stage) {
    case MergeStage::kQueued: return v1::MERGE_STAGE_QUEUED;
    case MergeStage::kFeatures: return v1::MERGE_STAGE_FEATURES;
    case MergeStage::kLoops: return v1::MERGE_STAGE_LOOPS;
    case MergeStage::kRegistration: return v1::MERGE_STAGE_REGISTRATION;
    case MergeStage::kOptimisation: return v1::MERGE_STAGE_OPTIMISATION;
    case MergeStage::kChange: return v1::MERGE_STAGE_CHANGE;
    case MergeStage::kCommit: return v1::MERGE_STAGE_COMMIT;
    case MergeStage::kDone: return v1::MERGE_STAGE_DONE;
  }
  return v1::MERGE_STAGE_UNSPECIFIED;
}

core::merge::MergeStage FromProto(v1::MergeStage stage) {
  using core::merge::MergeStage;
  switch (stage) {
    case v1::MERGE_STAGE_FEATURES: return MergeStage::kFeatures;
    case v1::MERGE_STAGE_LOOPS: return MergeStage::kLoops;
    case v1::MERGE_STAGE_REGISTRATION: return MergeStage::kRegistration;
    case v1::MERGE_STAGE_OPTIMISATION: return MergeStage::kOptimisation;
    case v1::MERGE_STAGE_CHANGE: return MergeStage::kChange;
    case v1::MERGE_STAGE_COMMIT: return MergeStage::kCommit;
    case v1::MERGE_STAGE_DONE: return MergeStage::kDone;
    default: return MergeStage::kQueued;
  }
}

void ToProto(const core::SessionSummary& in, v1::SessionSummary* out) {
  out->set_id(in.id);
  out->set_name(in.name);
  out->set_device(in.device);
  out->set_started_at_ms(in.started_at_ms);
  out->set_uploaded_at_ms(in.uploaded_at_ms);
  out->set_state(ToProto(in.state));
  out->set_reason(in.reason);
  out->set_vertex_count(in.vertex_count);
  out->set_edge_count(in.edge_count);
  out->set_keyframe_count(in.keyframe_count);
  out->set_blob_bytes(in.blob_bytes);
  out->set_content_digest(in.content_digest);
  out->set_upload_seq(in.upload_seq);
  out->set_retry_may_help(in.retry_may_help);
  out->set_automatic_retries(in.automatic_retries);
  out->set_automatic_retries_left(in.automatic_retries_left);
}

core::Pose FromProto(const v1::Pose& p) {
  core::Pose pose;
  pose.translation = {p.tx(), p.ty(), p.tz()};
  pose.rotation = Eigen::Quaterniond(p.qw(), p.qx(), p.qy(), p.qz());
  return pose;
}

core::StatusOr<core::CameraCalibration> FromProto(const v1::CameraCalibration& cam) {
  core::CameraCalibration out;
  out.width = cam.width();
  out.height = cam.height();
  out.fx = cam.fx();
  out.fy = cam.fy();
  out.cx = cam.cx();
  out.cy = cam.cy();
  out.depth_scale = cam.depth_scale();
  if (!cam.has_t_base_camera()) return core::InvalidArgument("camera has no t_base_camera pose");
  out.T_base_camera = FromProto(cam.t_base_camera());
  out.stereo_baseline = cam.stereo_baseline();
  return out;
}

core::StatusOr<core::SessionHeader> FromProto(const v1::SessionHeader& in) {
  core::SessionHeader out;
  out.id = in.id();
  out.name = in.name();
  out.device = in.device();
  out.started_at_ms = in.started_at_ms();
  if (!in.has_camera()) return core::InvalidArgument("session header has no camera calibration");
  auto camera = FromProto(in.camera());
  if (!camera.ok()) return camera.status();
  out.camera = *camera;
  out.vertices.reserve(in.vertices_size());
  for (const v1::Vertex& v : in.vertices()) {
    if (!v.has_t_m_b()) {
      return core::InvalidArgument("vertex " + std::to_string(v.id()) + ": no t_m_b pose");
    }
    out.vertices.push_back({v.id(), v.timestamp(), FromProto(v.t_m_b()), v.label()});
  }
  out.edges.reserve(in.edges_size());
  for (const v1::Edge& e : in.edges()) {
    const std::string name = "edge " + std::to_string(e.from()) + " -> " + std::to_string(e.to());
    if (!e.has_t_from_to()) return core::InvalidArgument(name + ": no t_from_to pose");
    if (e.information_size() != 36) {
      return core::InvalidArgument(name + ": information has " +
                                   std::to_string(e.information_size()) +
                                   " values, must have 36 (6x6 row-major)");
    }
    core::Edge edge;
    edge.from = e.from();
    edge.to = e.to();
    edge.T_from_to = FromProto(e.t_from_to());
    for (int i = 0; i < 36; ++i) edge.information(i / 6, i % 6) = e.information(i);
    switch (e.kind()) {
      case v1::EDGE_KIND_ODOMETRY: edge.kind = core::EdgeKind::kOdometry; break;
      case v1::EDGE_KIND_LOOP: edge.kind = core::EdgeKind::kLoop; break;
      case v1::EDGE_KIND_INTER_SESSION: edge.kind = core::EdgeKind::kInterSession; break;
      default:
        return core::InvalidArgument(name + ": kind is not set (odometry, loop or inter_session)");
    }
    out.edges.push_back(edge);
  }
  return out;
}

core::StatusOr<core::Keyframe> FromProto(const v1::Keyframe& in) {
  core::Keyframe out;
  out.vertex_id = in.vertex_id();
  out.color_png = in.color_png();
  out.depth_png = in.depth_png();
  out.right_png = in.right_png();
  const std::string& cloud = in.cloud_xyz();
  if (cloud.size() % (3 * sizeof(float)) != 0) {
    return core::InvalidArgument("keyframe " + std::to_string(in.vertex_id()) + ": cloud_xyz has " +
                                 std::to_string(cloud.size()) +
                                 " bytes, not a whole number of float32 x, y, z triples");
  }
  out.cloud.resize(cloud.size() / (3 * sizeof(float)));
  for (size_t i = 0; i < out.cloud.size(); ++i) {
    std::memcpy(out.cloud[i].data(), cloud.data() + i * 3 * sizeof(float), 3 * sizeof(float));
  }
  return out;
}

core::StatusOr<core::SessionSummary> FromProto(const v1::SessionSummary& in) {
  core::SessionSummary out;
  out.id = in.id();
  out.name = in.name();
  out.device = in.device();
  out.started_at_ms = in.started_at_ms();
  out.uploaded_at_ms = in.uploaded_at_ms();
  out.state = FromProto(in.state());
  out.reason = in.reason();
  out.vertex_count = in.vertex_count();
  out.edge_count = in.edge_count();
  out.keyframe_count = in.keyframe_count();
  out.blob_bytes = in.blob_bytes();
  out.content_digest = in.content_digest();
  out.upload_seq = in.upload_seq();
  out.retry_may_help = in.retry_may_help();
  out.automatic_retries = in.automatic_retries();
  out.automatic_retries_left = in.automatic_retries_left();
  return out;
}

}  // namespace exomap::api
