#include "server/services.h"

#include <spdlog/spdlog.h>

#include <exception>

#include "server/handlers/map_export_handlers.h"
#include "server/handlers/localization_handlers.h"
#include "server/handlers/map_handlers.h"
#include "server/handlers/navigation_handlers.h"
#include "server/handlers/session_handlers.h"
#include "server/handlers/upload_session_handler.h"
#include "server/handlers/version_handlers.h"

namespace exomap::server {
namespace {

// Runs a handler; an exception escaping it is a bug, reported as INTERNAL, never a crash.
template <typename Fn>
grpc::Status Guard(const char* rpc_name, Fn&& fn) {
  try {
    return fn();
  } catch (const std::exception& e) {
    spdlog::error("{}: unexpected exception: {}", rpc_name, e.what());
    return grpc::Status(grpc::StatusCode::INTERNAL, std::string("internal error: ") + e.what());
  }
}

}  // namespace

grpc::Status SessionServiceImpl::UploadSession(grpc::ServerContext* rpc,
                                               grpc::ServerReader<v1::UploadSessionRequest>* reader,
                                               v1::UploadSessionResponse* response) {
  return Guard("UploadSession", [&] { return HandleUploadSession(ctx_, rpc, reader, response); });
}

grpc::Status SessionServiceImpl::GetSession(grpc::ServerContext*, const v1::GetSessionRequest* request,
                                            v1::GetSessionResponse* response) {
  return Guard("GetSession", [&] { return HandleGetSession(ctx_, *request, response); });
}

grpc::Status SessionServiceImpl::WatchSession(grpc::ServerContext* rpc,
                                              const v1::WatchSessionRequest* request,
                                              grpc::ServerWriter<v1::MergeProgress>* writer) {
  return Guard("WatchSession", [&] { return HandleWatchSession(ctx_, rpc, *request, writer); });
}

grpc::Status MapServiceImpl::GetTrajectory(grpc::ServerContext*,
                                           const v1::GetTrajectoryRequest* request,
                                           v1::GetTrajectoryResponse* response) {
  return Guard("GetTrajectory", [&] { return HandleGetTrajectory(ctx_, *request, response); });
}

grpc::Status MapServiceImpl::PlanPath(grpc::ServerContext* rpc, const v1::PlanPathRequest* request,
                                      v1::PlanPathResponse* response) {
  return Guard("PlanPath", [&] { return HandlePlanPath(ctx_, rpc, *request, response); });
}

grpc::Status MapServiceImpl::WatchMap(grpc::ServerContext* rpc, const v1::WatchMapRequest* request,
                                      grpc::ServerWriter<v1::MapEvent>* writer) {
  return Guard("WatchMap", [&] { return HandleWatchMap(ctx_, rpc, *request, writer); });
}

grpc::Status MapServiceImpl::GetElevationMap(grpc::ServerContext*,
                                             const v1::GetElevationMapRequest* request,
                                             v1::GetElevationMapResponse* response) {
  return Guard("GetElevationMap",
               [&] { return HandleGetElevationMap(ctx_, *request, response); });
}

grpc::Status AdminServiceImpl::ListSessions(grpc::ServerContext*,
                                            const v1::ListSessionsRequest* request,
                                            v1::ListSessionsResponse* response) {
  return Guard("ListSessions", [&] { return HandleListSessions(ctx_, *request, response); });
}

grpc::Status AdminServiceImpl::DeleteSession(grpc::ServerContext*,
                                             const v1::DeleteSessionRequest* request,
                                             v1::DeleteSessionResponse* response) {
  return Guard("DeleteSession", [&] { return HandleDeleteSession(ctx_, *request, response); });
}

grpc::Status AdminServiceImpl::ListVersions(grpc::ServerContext*,
                                            const v1::ListVersionsRequest* request,
                                            v1::ListVersionsResponse* response) {
  return Guard("ListVersions", [&] { return HandleListVersions(ctx_, *request, response); });
}

grpc::Status AdminServiceImpl::Rollback(grpc::ServerContext*, const v1::RollbackRequest* request,
                                        v1::RollbackResponse* response) {
  return Guard("Rollback", [&] { return HandleRollback(ctx_, *request, response); });
}

grpc::Status AdminServiceImpl::RemergeSession(grpc::ServerContext*,
                                              const v1::RemergeSessionRequest* request,
                                              v1::RemergeSessionResponse* response) {
  return Guard("RemergeSession", [&] { return HandleRemergeSession(ctx_, *request, response); });
}

grpc::Status AdminServiceImpl::RetrainVocabulary(grpc::ServerContext*,
                                                 const v1::RetrainVocabularyRequest* request,
                                                 v1::RetrainVocabularyResponse* response) {
  return Guard("RetrainVocabulary",
               [&] { return HandleRetrainVocabulary(ctx_, *request, response); });
}

grpc::Status MapServiceImpl::GetChanges(grpc::ServerContext*, const v1::GetChangesRequest* request,
                                        v1::GetChangesResponse* response) {
  return Guard("GetChanges", [&] { return HandleGetChanges(ctx_, *request, response); });
}

grpc::Status MapServiceImpl::ExportMap(grpc::ServerContext* rpc, const v1::ExportMapRequest* request,
                                       grpc::ServerWriter<v1::MapChunk>* writer) {
  return Guard("ExportMap", [&] { return HandleExportMap(ctx_, rpc, *request, writer); });
}

grpc::Status MapServiceImpl::Localize(grpc::ServerContext*, const v1::LocalizeRequest* request,
                                      v1::LocalizeResponse* response) {
  return Guard("Localize", [&] { return HandleLocalize(ctx_, *request, response); });
}

grpc::Status MapServiceImpl::TrackSession(
    grpc::ServerContext* rpc,
    grpc::ServerReaderWriter<v1::TrackSessionResponse, v1::TrackSessionRequest>* stream) {
  return Guard("TrackSession", [&] { return HandleTrackSession(ctx_, rpc, stream); });
}

}  // namespace exomap::server
