#pragma once
// The gRPC service classes: each RPC forwards to its handler in server/handlers/.

#include "exomap/v1/admin_service.grpc.pb.h"
#include "exomap/v1/map_service.grpc.pb.h"
#include "exomap/v1/session_service.grpc.pb.h"
#include "server/service_context.h"

namespace exomap::server {

class SessionServiceImpl final : public v1::SessionService::Service {
 public:
  // Registers UploadSession to receive its messages as bytes (UploadSessionBytes).
  explicit SessionServiceImpl(ServiceContext& ctx);
  // UploadSession with the messages unparsed: the handler parses them, so that one that does
  // not parse gets an error saying so (see HandleUploadSession).
  grpc::Status UploadSessionBytes(grpc::ServerContext* rpc,
                                  grpc::ServerReader<grpc::ByteBuffer>* reader,
                                  v1::UploadSessionResponse* response);
  grpc::Status GetSession(grpc::ServerContext* rpc, const v1::GetSessionRequest* request,
                          v1::GetSessionResponse* response) override;
  grpc::Status WatchSession(grpc::ServerContext* rpc, const v1::WatchSessionRequest* request,
                            grpc::ServerWriter<v1::MergeProgress>* writer) override;

 private:
  ServiceContext& ctx_;
};

class AdminServiceImpl final : public v1::AdminService::Service {
 public:
  explicit AdminServiceImpl(ServiceContext& ctx) : ctx_(ctx) {}
  grpc::Status ListSessions(grpc::ServerContext* rpc, const v1::ListSessionsRequest* request,
                            v1::ListSessionsResponse* response) override;
  grpc::Status DeleteSession(grpc::ServerContext* rpc, const v1::DeleteSessionRequest* request,
                             v1::DeleteSessionResponse* response) override;
  grpc::Status ListVersions(grpc::ServerContext* rpc, const v1::ListVersionsRequest* request,
                            v1::ListVersionsResponse* response) override;
  grpc::Status Rollback(grpc::ServerContext* rpc, const v1::RollbackRequest* request,
                        v1::RollbackResponse* response) override;
  grpc::Status RemergeSession(grpc::ServerContext* rpc, const v1::RemergeSessionRequest* request,
                              v1::RemergeSessionResponse* response) override;
  grpc::Status RetrainVocabulary(grpc::ServerContext* rpc,
                                 const v1::RetrainVocabularyRequest* request,
                                 v1::RetrainVocabularyResponse* response) override;

 private:
  ServiceContext& ctx_;
};

class MapServiceImpl final : public v1::MapService::Service {
 public:
  explicit MapServiceImpl(ServiceContext& ctx) : ctx_(ctx) {}
  grpc::Status GetTrajectory(grpc::ServerContext* rpc, const v1::GetTrajectoryRequest* request,
                             v1::GetTrajectoryResponse* response) override;
  grpc::Status PlanPath(grpc::ServerContext* rpc, const v1::PlanPathRequest* request,
                        v1::PlanPathResponse* response) override;
  grpc::Status WatchMap(grpc::ServerContext* rpc, const v1::WatchMapRequest* request,
                        grpc::ServerWriter<v1::MapEvent>* writer) override;
  grpc::Status GetElevationMap(grpc::ServerContext* rpc, const v1::GetElevationMapRequest* request,
                               v1::GetElevationMapResponse* response) override;
  grpc::Status GetChanges(grpc::ServerContext* rpc, const v1::GetChangesRequest* request,
                          v1::GetChangesResponse* response) override;
  grpc::Status ExportMap(grpc::ServerContext* rpc, const v1::ExportMapRequest* request,
                         grpc::ServerWriter<v1::MapChunk>* writer) override;
  grpc::Status Localize(grpc::ServerContext* rpc, const v1::LocalizeRequest* request,
                        v1::LocalizeResponse* response) override;
  grpc::Status TrackSession(
      grpc::ServerContext* rpc,
      grpc::ServerReaderWriter<v1::TrackSessionResponse, v1::TrackSessionRequest>* stream)
      override;

 private:
  ServiceContext& ctx_;
};

}  // namespace exomap::server
