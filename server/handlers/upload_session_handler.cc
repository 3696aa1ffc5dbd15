#include "server/handlers/upload_session_handler.h"

#include <spdlog/spdlog.h>

#include <unordered_set>

#include "api/session_convert.h"
#include "core/session/session_validation.h"
#include "server/client_text.h"
#include "server/feature_pool.h"
#include "server/grpc_status.h"
#include "server/idle_watchdog.h"
#include "server/merge_queue.h"
#include "server/session_id.h"
#include "server/upload_spool.h"
#include "storage/prepared_keyframe.h"
#include "storage/session_digest.h"
#include "storage/sqlite_store.h"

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
grpc::Status ReadHeader(const ServiceContext& ctx, UploadStream* stream,
                        core::SessionHeader* out) {
  v1::UploadSessionRequest request;
  bool ended = false;
  if (grpc::Status s = stream->Read(&request, &ended); !s.ok()) return s;
  if (ended) return Invalid("upload stream is empty: send the header first");
  if (!request.has_header()) {
    return Invalid("the first message of an upload must be the session header");
  }
  core::StatusOr<core::SessionHeader> header = api::FromProto(request.header());
  if (!header.ok()) return ToGrpcStatus(header.status());
  header->id = NormalizedSessionId(header->id);
  out->id = header->id;  // names the upload in the log should the header be refused
  core::Status valid = core::ValidateSessionHeader(*header, ctx.config.upload_limits);
  if (!valid.ok()) return ToGrpcStatus(valid);
  *out = std::move(header).value();
  return grpc::Status::OK;
}

// Reads keyframes until the client closes the stream, validating each, handing its colour
// image to the feature pool (when there is one) and writing it to `spool`; only the
// keyframe being read is held in memory.
grpc::Status ReadKeyframes(const ServiceContext& ctx, grpc::ServerContext* rpc,
                           UploadStream* stream, const core::SessionHeader& header,
                           UploadSpool* spool, PendingFeatures* features) {
  std::unordered_set<int64_t> vertex_ids;
  for (const core::Vertex& v : header.vertices) vertex_ids.insert(v.id);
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
    core::StatusOr<core::Keyframe> keyframe = api::FromProto(request.keyframe());
    if (!keyframe.ok()) return ToGrpcStatus(keyframe.status());
    const int64_t id = keyframe->vertex_id;
    if (!vertex_ids.count(id)) {
      return Invalid("keyframe for unknown vertex " + std::to_string(id));
    }
    if (spool->keyframes().count(id)) {
      return Invalid("keyframe for vertex " + std::to_string(id) + " sent twice");
    }
    core::Status valid = core::ValidateKeyframe(*keyframe, header.camera, ctx.config.upload_limits);
    if (!valid.ok()) return ToGrpcStatus(valid);
    if (ctx.features != nullptr && !keyframe->color_png.empty()) {
      features->emplace_back(id, ctx.features->Extract("vertex " + std::to_string(id),
                                                       std::make_shared<const std::string>(
                                                           std::move(keyframe->color_png))));
    }
    core::Status spooled = spool->Append(id, request.keyframe().SerializeAsString());
    if (!spooled.ok()) return ToGrpcStatus(spooled);
  }
  return grpc::Status::OK;
}

// INVALID_ARGUMENT naming the first vertex (in the header's order) without a keyframe.
grpc::Status CheckEveryVertexHasAKeyframe(const core::SessionHeader& header,
                                          const UploadSpool& spool) {
  for (const core::Vertex& v : header.vertices) {
    if (!spool.keyframes().count(v.id)) {
      return Invalid("vertex " + std::to_string(v.id) + ": no keyframe");
    }
  }
  return grpc::Status::OK;
}

// The keyframe of `vertex_id` as the client sent it, read back from the spool.
core::StatusOr<core::Keyframe> SpooledKeyframe(const UploadSpool& spool, int64_t vertex_id) {
  core::StatusOr<std::string> bytes = spool.Read(vertex_id);
  if (!bytes.ok()) return bytes.status();
  v1::Keyframe message;
  if (!message.ParseFromString(*bytes)) {
    return core::Internal("the upload's temporary file holds a damaged keyframe of vertex " +
                          std::to_string(vertex_id));
  }
  return api::FromProto(message);
}

// Reads the spooled keyframes back in vertex order, a keyframe at a time: returns the
// session's content digest (storage::SessionDigest) and writes each keyframe, prepared for
// the store (checksums, compression: storage::PrepareKeyframe), to `prepared`, so that the
// store's write lock is held only for the inserts. `raw` is closed (its disk freed) after.
core::StatusOr<std::string> DigestAndPrepare(const core::SessionHeader& header,
                                             std::unique_ptr<UploadSpool> raw,
                                             UploadSpool* prepared) {
  storage::SessionDigester digester(header, raw->keyframes().size());
  for (const auto& [vertex_id, extent] : raw->keyframes()) {
    core::StatusOr<core::Keyframe> keyframe = SpooledKeyframe(*raw, vertex_id);
    if (!keyframe.ok()) return keyframe.status();
    digester.Add(*keyframe);
    core::StatusOr<std::string> bytes = storage::PrepareKeyframe(*keyframe);
    if (!bytes.ok()) return bytes.status();
    EXOMAP_RETURN_IF_ERROR(prepared->Append(vertex_id, *bytes));
  }
  std::string digest = digester.Finish();
  if (digest.empty()) return core::ResourceExhausted("SHA-256 failed (out of memory?)");
  return digest;
}

// Stores the header and the spooled keyframes in one transaction, a keyframe at a time.
core::StatusOr<core::PutSessionResult> StoreSpooled(ServiceContext& ctx,
                                                    const core::SessionHeader& header,
                                                    std::unique_ptr<UploadSpool> raw) {
  if (ctx.sqlite == nullptr) return core::Internal("exomapd has no store to upload into");
  core::StatusOr<std::unique_ptr<UploadSpool>> prepared =
      UploadSpool::Create(SpoolDirectoryOf(ctx.config.store_path));
  if (!prepared.ok()) return prepared.status();
  const UploadSpool& spool = **prepared;
  core::StatusOr<std::string> digest = DigestAndPrepare(header, std::move(raw), prepared->get());
  if (!digest.ok()) return digest.status();
  auto next = spool.keyframes().begin();
  return ctx.sqlite->PutSessionFrom(
      header, static_cast<int64_t>(spool.keyframes().size()), *digest,
      [&]() -> core::StatusOr<std::optional<std::string>> {
        if (next == spool.keyframes().end()) return std::optional<std::string>();
        core::StatusOr<std::string> bytes = spool.Read((next++)->first);
        if (!bytes.ok()) return bytes.status();
        return std::optional<std::string>(std::move(bytes).value());
      });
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
  core::SessionHeader header;
  PendingFeatures features;
  std::unique_ptr<UploadSpool> spool;
  UploadStream stream(reader, ctx.upload_watchdog, rpc);
  grpc::Status status = ReadHeader(ctx, &stream, &header);
  if (status.ok()) {
    core::StatusOr<std::unique_ptr<UploadSpool>> made =
        UploadSpool::Create(SpoolDirectoryOf(ctx.config.store_path));
    status = made.ok() ? grpc::Status::OK : ToGrpcStatus(made.status());
    if (made.ok()) spool = std::move(made).value();
  }
  if (status.ok()) status = ReadKeyframes(ctx, rpc, &stream, header, spool.get(), &features);
  if (status.ok()) status = CheckEveryVertexHasAKeyframe(header, *spool);
  if (status.ok() && rpc->IsCancelled()) {
    status = grpc::Status(grpc::StatusCode::CANCELLED, "upload cancelled");
  }
  if (!status.ok()) {
    spdlog::warn("upload of session '{}' refused: {}", ClientText(header.id),
                 BoundedMessage(status.error_message()));
    return status;
  }
  core::StatusOr<core::PutSessionResult> put = StoreSpooled(ctx, header, std::move(spool));
  if (!put.ok()) {
    spdlog::warn("upload of session {} not stored: {}", header.id,
                 BoundedMessage(put.status().ToString()));
    return ToGrpcStatus(put.status());
  }
  if (put->summary.state == core::SessionState::kReceived) {
    if (!put->already_stored) StoreFeatures(ctx, put->summary.id, &features);
    ctx.merges->Enqueue(put->summary.id);
  }
  api::ToProto(put->summary, response->mutable_session());
  response->set_already_stored(put->already_stored);
  spdlog::info("session {} '{}' {} ({} vertices, {} keyframes, {} bytes)", put->summary.id,
               ClientText(put->summary.name), put->already_stored ? "was already stored" : "stored",
               put->summary.vertex_count, put->summary.keyframe_count, put->summary.blob_bytes);
  return grpc::Status::OK;
}

}  // namespace exomap::server
