#include "server/handlers/upload_session_handler.h"

#include <spdlog/spdlog.h>

#include <unordered_set>

#include "core/session/session_validation.h"
#include "server/client_text.h"
#include "server/convert/session_convert.h"
#include "server/feature_pool.h"
#include "server/grpc_status.h"
#include "server/idle_watchdog.h"
#include "server/merge_queue.h"
#include "server/session_id.h"
#include "storage/session_digest.h"

namespace exomap::server {
namespace {

// Features being extracted from the keyframes received so far, by vertex id.
using PendingFeatures = std::vector<std::pair<int64_t, std::future<FeaturePool::Result>>>;

grpc::Status Invalid(const std::string& message) {
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, message);
}

// The messages of an upload stream, parsed here so that bytes which are not an
// UploadSessionRequest are told apart from the stream's end. Each read is watched: a client
// that sends nothing for calls.upload_idle_timeout_seconds has its call cancelled.
class UploadStream {
 public:
  UploadStream(grpc::ServerReader<grpc::ByteBuffer>* reader, IdleWatchdog* watchdog,
               grpc::ServerContext* rpc)
      : reader_(reader), watchdog_(watchdog), watch_(watchdog, rpc) {}

  // The next message in `request`: OK; OK with *ended set when the client closed the
  // stream (or it broke); INVALID_ARGUMENT naming the message when it does not parse; the
  // watchdog's status when the client was idle too long.
  grpc::Status Read(v1::UploadSessionRequest* request, bool* ended) {
    grpc::ByteBuffer bytes;
    watch_.BeginWait();
    *ended = !reader_->Read(&bytes);
    watch_.EndWait();
    if (*ended && watch_.timed_out()) return watchdog_->status();
    if (*ended) return grpc::Status::OK;
    const int64_t index = read_++;
    if (grpc::SerializationTraits<v1::UploadSessionRequest>::Deserialize(&bytes, request).ok()) {
      return grpc::Status::OK;
    }
    return Invalid((index == 0 ? std::string("the first message")
                               : "message " + std::to_string(index)) +
                   " of the upload could not be read (not a valid UploadSessionRequest?)");
  }

 private:
  grpc::ServerReader<grpc::ByteBuffer>* reader_;
  IdleWatchdog* watchdog_;  // null: reads are not watched
  IdleWatchdog::Watch watch_;
  int64_t read_ = 0;
};

// Reads the stream's first message, which must be a valid header.
grpc::Status ReadHeader(const ServiceContext& ctx, UploadStream* stream, core::Session* session) {
  v1::UploadSessionRequest request;
  bool ended = false;
  if (grpc::Status s = stream->Read(&request, &ended); !s.ok()) return s;
  if (ended) return Invalid("upload stream is empty: send the header first");
  if (!request.has_header()) {
    return Invalid("the first message of an upload must be the session header");
  }
  core::StatusOr<core::SessionHeader> header = convert::FromProto(request.header());
  if (!header.ok()) return ToGrpcStatus(header.status());
  header->id = NormalizedSessionId(header->id);
  session->header.id = header->id;  // names the upload in the log should the header be refused
  core::Status valid = core::ValidateSessionHeader(*header, ctx.config.upload_limits);
  if (!valid.ok()) return ToGrpcStatus(valid);
  session->header = std::move(header).value();
  return grpc::Status::OK;
}

// Reads keyframes until the client closes the stream, validating each and handing its
// colour image to the feature pool (when there is one).
grpc::Status ReadKeyframes(const ServiceContext& ctx, grpc::ServerContext* rpc,
                           UploadStream* stream, core::Session* session,
                           PendingFeatures* features) {
  std::unordered_set<int64_t> vertex_ids;
  for (const core::Vertex& v : session->header.vertices) vertex_ids.insert(v.id);
  std::unordered_set<int64_t> received;
  int64_t upload_bytes = 0;
  v1::UploadSessionRequest request;
  while (true) {
    bool ended = false;
    if (grpc::Status s = stream->Read(&request, &ended); !s.ok()) return s;
    if (ended) break;
    if (rpc->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "upload cancelled");
    if (request.has_header()) return Invalid("a second session header arrived after the first");
    if (!request.has_keyframe()) return Invalid("an upload message carries neither header nor keyframe");
    upload_bytes += static_cast<int64_t>(request.ByteSizeLong());
    if (upload_bytes > ctx.config.max_upload_bytes) {
      return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                          "upload exceeds max_upload_bytes (" +
                              std::to_string(ctx.config.max_upload_bytes) + " bytes)");
    }
    core::StatusOr<core::Keyframe> keyframe = convert::FromProto(request.keyframe());
    if (!keyframe.ok()) return ToGrpcStatus(keyframe.status());
    const int64_t id = keyframe->vertex_id;
    if (!vertex_ids.count(id)) {
      return Invalid("keyframe for unknown vertex " + std::to_string(id));
    }
    if (!received.insert(id).second) {
      return Invalid("keyframe for vertex " + std::to_string(id) + " sent twice");
    }
    core::Status valid =
        core::ValidateKeyframe(*keyframe, session->header.camera, ctx.config.upload_limits);
    if (!valid.ok()) return ToGrpcStatus(valid);
    if (ctx.features != nullptr && !keyframe->color_png.empty()) {
      features->emplace_back(id, ctx.features->Extract("vertex " + std::to_string(id),
                                                       std::make_shared<const std::string>(
                                                           keyframe->color_png)));
    }
    session->keyframes.push_back(std::move(keyframe).value());
  }
  return grpc::Status::OK;
}

// Stores the features extracted during the upload. Nothing here refuses the upload: a
// keyframe whose features are missing (an extraction error, a failed write) has them
// computed again by the merge, which reports any error as the merge's outcome.
void StoreFeatures(ServiceContext& ctx, const std::string& session_id, PendingFeatures* features) {
  int stored = 0;
  for (auto& [vertex_id, future] : *features) {
    FeaturePool::Result blobs = future.get();
    if (!blobs.ok()) {
      spdlog::warn("session {}: features left to the merge: {}", session_id,
                   BoundedMessage(blobs.status().message()));
      continue;
    }
    core::Status put = core::merge::PutFeatureBlobs(*ctx.store, session_id, vertex_id, *blobs);
    if (!put.ok()) {
      spdlog::warn("session {}: features of vertex {} not stored: {}", session_id, vertex_id,
                   BoundedMessage(put.message()));
      continue;
    }
    ++stored;
  }
  spdlog::debug("session {}: features of {} keyframes stored with the upload", session_id, stored);
}

}  // namespace

grpc::Status HandleUploadSession(ServiceContext& ctx, grpc::ServerContext* rpc,
                                 grpc::ServerReader<grpc::ByteBuffer>* reader,
                                 v1::UploadSessionResponse* response) {
  if (ctx.shutting_down) {
    return grpc::Status(grpc::StatusCode::UNAVAILABLE, "exomapd is shutting down; retry later");
  }
  core::Session session;
  PendingFeatures features;
  UploadStream stream(reader, ctx.upload_watchdog, rpc);
  grpc::Status status = ReadHeader(ctx, &stream, &session);
  if (status.ok()) status = ReadKeyframes(ctx, rpc, &stream, &session, &features);
  if (status.ok()) status = ToGrpcStatus(core::ValidateSession(session, ctx.config.upload_limits));
  if (status.ok() && rpc->IsCancelled()) {
    status = grpc::Status(grpc::StatusCode::CANCELLED, "upload cancelled");
  }
  if (!status.ok()) {
    spdlog::warn("upload of session '{}' refused: {}", ClientText(session.header.id),
                 BoundedMessage(status.error_message()));
    return status;
  }
  core::StatusOr<core::PutSessionResult> put =
      ctx.store->PutSession(session, storage::SessionDigest(session));
  if (!put.ok()) {
    spdlog::warn("upload of session {} not stored: {}", session.header.id,
                 BoundedMessage(put.status().ToString()));
    return ToGrpcStatus(put.status());
  }
  if (put->summary.state == core::SessionState::kReceived) {
    if (!put->already_stored) StoreFeatures(ctx, put->summary.id, &features);
    ctx.merges->Enqueue(put->summary.id);
  }
  convert::ToProto(put->summary, response->mutable_session());
  response->set_already_stored(put->already_stored);
  spdlog::info("session {} '{}' {} ({} vertices, {} keyframes, {} bytes)", put->summary.id,
               ClientText(put->summary.name), put->already_stored ? "was already stored" : "stored",
               put->summary.vertex_count, put->summary.keyframe_count, put->summary.blob_bytes);
  return grpc::Status::OK;
}

}  // namespace exomap::server
