#include "server/services.h"

#include <google/protobuf/descriptor.h>
#include <spdlog/spdlog.h>

#include <exception>
#include <stdexcept>
#include <string>
#include <string_view>

#include "server/auth/audit_log.h"
#include "server/auth/authorizer.h"
#include "server/auth/method_policy.h"
#include "server/call_slots.h"
#include "server/handlers/localization_handlers.h"
#include "server/handlers/map_export_handlers.h"
#include "server/handlers/map_handlers.h"
#include "server/handlers/navigation_handlers.h"
#include "server/handlers/session_handlers.h"
#include "server/handlers/upload_session_handler.h"
#include "server/handlers/version_handlers.h"

namespace exomap::server {
namespace {

// Runs a handler; an exception escaping it is a bug, reported as INTERNAL, never a crash.
template <typename Fn>
grpc::Status RunCaught(std::string_view method, Fn&& fn) {
  try {
    return fn();
  } catch (const std::exception& e) {
    spdlog::error("{}: unexpected exception: {}", auth::ShortMethodName(method), e.what());
    return grpc::Status(grpc::StatusCode::INTERNAL, std::string("internal error: ") + e.what());
  }
}

// Every RPC goes through here: the caller's role is checked against `method`'s policy
// (server/auth/method_policy.cc) before the handler runs; a denied call never reaches it.
// The long-lived calls (uploads, WatchMap, WatchSession, TrackSession, ExportMap) then take a
// slot (RunInSlot, ctx.upload_slots / ctx.stream_slots), so a denied call takes none.
template <typename Fn>
grpc::Status Guard(ServiceContext& ctx, grpc::ServerContext* rpc, std::string_view method,
                   Fn&& fn) {
  const auth::Decision decision = auth::AuthorizeCall(ctx.auth, *rpc, method);
  if (!decision.allowed()) return decision.status;
  return RunCaught(method, fn);
}

// Guard for the admin actions that change the store: the call, allowed or not, gets a
// line in the audit log with its main `argument` and how it ended.
template <typename Fn>
grpc::Status AuditedGuard(ServiceContext& ctx, grpc::ServerContext* rpc, std::string_view method,
                          const std::string& argument, Fn&& fn) {
  const auth::Decision decision = auth::AuthorizeCall(ctx.auth, *rpc, method);
  const grpc::Status status = decision.allowed() ? RunCaught(method, fn) : decision.status;
  if (ctx.audit) {
    ctx.audit->Write({std::string(auth::ShortMethodName(method)), argument, decision.who,
                      decision.role, rpc->peer(), status});
  }
  return status;
}

constexpr char kSession[] = "/exomap.v1.SessionService/";
constexpr char kAdmin[] = "/exomap.v1.AdminService/";
constexpr char kMap[] = "/exomap.v1.MapService/";

std::string Method(const char* service, const char* name) { return std::string(service) + name; }

// The index the generated SessionService gives UploadSession: gRPC numbers a service's
// methods in the order of the proto file, which is the descriptor's order too.
int UploadSessionMethodIndex() {
  const google::protobuf::ServiceDescriptor* service =
      google::protobuf::DescriptorPool::generated_pool()->FindServiceByName(
          v1::SessionService::service_full_name());
  const google::protobuf::MethodDescriptor* method =
      service == nullptr ? nullptr : service->FindMethodByName("UploadSession");
  if (method == nullptr) throw std::logic_error("exomap.v1.SessionService has no UploadSession");
  return method->index();
}

}  // namespace

// MarkMethodStreamed swaps UploadSession's handler for one that reads bytes; gRPC then treats
// it as a bidi stream, which for the sync server differs from a client stream only in how
// many messages may go each way.
SessionServiceImpl::SessionServiceImpl(ServiceContext& ctx) : ctx_(ctx) {
  MarkMethodStreamed(
      UploadSessionMethodIndex(),
      new grpc::internal::ClientStreamingHandler<SessionServiceImpl, grpc::ByteBuffer,
                                                 v1::UploadSessionResponse>(
          [](SessionServiceImpl* service, grpc::ServerContext* rpc,
             grpc::ServerReader<grpc::ByteBuffer>* reader, v1::UploadSessionResponse* response) {
            return service->UploadSessionBytes(rpc, reader, response);
          },
          this));
}

grpc::Status SessionServiceImpl::UploadSessionBytes(grpc::ServerContext* rpc,
                                                    grpc::ServerReader<grpc::ByteBuffer>* reader,
                                                    v1::UploadSessionResponse* response) {
  return Guard(ctx_, rpc, Method(kSession, "UploadSession"), [&] {
    return RunInSlot(ctx_.upload_slots, [&] {
      return RunInSlot(ctx_.stream_slots,
                       [&] { return HandleUploadSession(ctx_, rpc, reader, response); });
    });
  });
}

grpc::Status SessionServiceImpl::GetSession(grpc::ServerContext* rpc,
                                            const v1::GetSessionRequest* request,
                                            v1::GetSessionResponse* response) {
  return Guard(ctx_, rpc, Method(kSession, "GetSession"),
               [&] { return HandleGetSession(ctx_, *request, response); });
}

grpc::Status SessionServiceImpl::WatchSession(grpc::ServerContext* rpc,
                                              const v1::WatchSessionRequest* request,
                                              grpc::ServerWriter<v1::MergeProgress>* writer) {
  return Guard(ctx_, rpc, Method(kSession, "WatchSession"), [&] {
    return RunInSlot(ctx_.stream_slots,
                     [&] { return HandleWatchSession(ctx_, rpc, *request, writer); });
  });
}

grpc::Status MapServiceImpl::GetTrajectory(grpc::ServerContext* rpc,
                                           const v1::GetTrajectoryRequest* request,
                                           v1::GetTrajectoryResponse* response) {
  return Guard(ctx_, rpc, Method(kMap, "GetTrajectory"),
               [&] { return HandleGetTrajectory(ctx_, *request, response); });
}

grpc::Status MapServiceImpl::PlanPath(grpc::ServerContext* rpc, const v1::PlanPathRequest* request,
                                      v1::PlanPathResponse* response) {
  return Guard(ctx_, rpc, Method(kMap, "PlanPath"),
               [&] { return HandlePlanPath(ctx_, rpc, *request, response); });
}

grpc::Status MapServiceImpl::WatchMap(grpc::ServerContext* rpc, const v1::WatchMapRequest* request,
                                      grpc::ServerWriter<v1::MapEvent>* writer) {
  return Guard(ctx_, rpc, Method(kMap, "WatchMap"), [&] {
    return RunInSlot(ctx_.stream_slots,
                     [&] { return HandleWatchMap(ctx_, rpc, *request, writer); });
  });
}

grpc::Status MapServiceImpl::GetElevationMap(grpc::ServerContext* rpc,
                                             const v1::GetElevationMapRequest* request,
                                             v1::GetElevationMapResponse* response) {
  return Guard(ctx_, rpc, Method(kMap, "GetElevationMap"),
               [&] { return HandleGetElevationMap(ctx_, *request, response); });
}

grpc::Status AdminServiceImpl::ListSessions(grpc::ServerContext* rpc,
                                            const v1::ListSessionsRequest* request,
                                            v1::ListSessionsResponse* response) {
  return Guard(ctx_, rpc, Method(kAdmin, "ListSessions"),
               [&] { return HandleListSessions(ctx_, *request, response); });
}

grpc::Status AdminServiceImpl::DeleteSession(grpc::ServerContext* rpc,
                                             const v1::DeleteSessionRequest* request,
                                             v1::DeleteSessionResponse* response) {
  return AuditedGuard(ctx_, rpc, Method(kAdmin, "DeleteSession"), "id=" + request->id(),
                      [&] {
                        return HandleDeleteSession(ctx_, *request, rpc->deadline(), response);
                      });
}

grpc::Status AdminServiceImpl::ListVersions(grpc::ServerContext* rpc,
                                            const v1::ListVersionsRequest* request,
                                            v1::ListVersionsResponse* response) {
  return Guard(ctx_, rpc, Method(kAdmin, "ListVersions"),
               [&] { return HandleListVersions(ctx_, *request, response); });
}

grpc::Status AdminServiceImpl::Rollback(grpc::ServerContext* rpc,
                                        const v1::RollbackRequest* request,
                                        v1::RollbackResponse* response) {
  return AuditedGuard(ctx_, rpc, Method(kAdmin, "Rollback"),
                      "to_version=" + std::to_string(request->to_version()),
                      [&] {
                        return HandleRollback(ctx_, *request, rpc->deadline(), response);
                      });
}

grpc::Status AdminServiceImpl::RemergeSession(grpc::ServerContext* rpc,
                                              const v1::RemergeSessionRequest* request,
                                              v1::RemergeSessionResponse* response) {
  return AuditedGuard(ctx_, rpc, Method(kAdmin, "RemergeSession"), "id=" + request->id(),
                      [&] {
                        return HandleRemergeSession(ctx_, *request, rpc->deadline(), response);
                      });
}

grpc::Status AdminServiceImpl::RetrainVocabulary(grpc::ServerContext* rpc,
                                                 const v1::RetrainVocabularyRequest* request,
                                                 v1::RetrainVocabularyResponse* response) {
  return AuditedGuard(ctx_, rpc, Method(kAdmin, "RetrainVocabulary"), "",
                      [&] { return HandleRetrainVocabulary(ctx_, *request, response); });
}

grpc::Status MapServiceImpl::GetChanges(grpc::ServerContext* rpc,
                                        const v1::GetChangesRequest* request,
                                        v1::GetChangesResponse* response) {
  return Guard(ctx_, rpc, Method(kMap, "GetChanges"),
               [&] { return HandleGetChanges(ctx_, *request, response); });
}

grpc::Status MapServiceImpl::ExportMap(grpc::ServerContext* rpc,
                                       const v1::ExportMapRequest* request,
                                       grpc::ServerWriter<v1::MapChunk>* writer) {
  return Guard(ctx_, rpc, Method(kMap, "ExportMap"), [&] {
    return RunInSlot(ctx_.stream_slots,
                     [&] { return HandleExportMap(ctx_, rpc, *request, writer); });
  });
}

grpc::Status MapServiceImpl::Localize(grpc::ServerContext* rpc, const v1::LocalizeRequest* request,
                                      v1::LocalizeResponse* response) {
  return Guard(ctx_, rpc, Method(kMap, "Localize"),
               [&] { return HandleLocalize(ctx_, *request, response); });
}

grpc::Status MapServiceImpl::TrackSession(
    grpc::ServerContext* rpc,
    grpc::ServerReaderWriter<v1::TrackSessionResponse, v1::TrackSessionRequest>* stream) {
  return Guard(ctx_, rpc, Method(kMap, "TrackSession"), [&] {
    return RunInSlot(ctx_.stream_slots, [&] { return HandleTrackSession(ctx_, rpc, stream); });
  });
}

}  // namespace exomap::server
