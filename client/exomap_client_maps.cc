// ExomapClient's map-version and export calls (AdminService versions, MapService exports).


#include "client/exomap_client.h"
#include "client/stubs.h"
#include "api/grpc_status.h"
#include "api/map_convert.h"
#include "api/session_convert.h"
#include "core/common/file_bytes.h"

namespace exomap::client {
namespace {

std::vector<Eigen::Vector3f> PointsFromXyz(const google::protobuf::RepeatedField<float>& xyz) {
  std::vector<Eigen::Vector3f> points;
  points.reserve(xyz.size() / 3);
  for (int i = 0; i + 2 < xyz.size(); i += 3) points.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
  return points;
}

}  // namespace

core::StatusOr<std::vector<MapVersion>> ExomapClient::ListVersions(int64_t* head) {
  auto context = MakeContext(options_.call_timeout);
  v1::ListVersionsResponse response;
  grpc::Status status = admin_->rpc->ListVersions(context.get(), v1::ListVersionsRequest(), &response);
  if (!status.ok()) return api::FromGrpcStatus(status);
  if (head) *head = response.head();
  std::vector<MapVersion> versions;
  for (const v1::MapVersion& v : response.versions()) {
    MapVersion version;
    version.info = api::FromProto(v, &version.has_octree);
    versions.push_back(std::move(version));
  }
  return versions;
}

core::StatusOr<core::RollbackResult> ExomapClient::Rollback(int64_t to_version) {
  auto context = MakeContext(options_.admin_timeout);
  v1::RollbackRequest request;
  request.set_to_version(to_version);
  v1::RollbackResponse response;
  grpc::Status status = admin_->rpc->Rollback(context.get(), request, &response);
  if (!status.ok()) return api::FromGrpcStatus(status);
  core::RollbackResult result{response.previous_head(), response.head(), {}};
  for (const std::string& id : response.rolled_back_sessions()) {
    result.rolled_back_sessions.push_back(id);
  }
  return result;
}

core::StatusOr<core::SessionSummary> ExomapClient::RemergeSession(const std::string& id) {
  auto context = MakeContext(options_.admin_timeout);
  v1::RemergeSessionRequest request;
  request.set_id(id);
  v1::RemergeSessionResponse response;
  grpc::Status status = admin_->rpc->RemergeSession(context.get(), request, &response);
  if (!status.ok()) return api::FromGrpcStatus(status);
  return api::FromProto(response.session());
}

core::StatusOr<VocabularyRetraining> ExomapClient::RetrainVocabulary() {
  auto context = MakeContext(options_.admin_timeout);
  v1::RetrainVocabularyResponse response;
  grpc::Status status =
      admin_->rpc->RetrainVocabulary(context.get(), v1::RetrainVocabularyRequest(), &response);
  if (!status.ok()) return api::FromGrpcStatus(status);
  return VocabularyRetraining{response.words(), response.training_sessions(),
                              response.keyframes_reindexed(), response.keyframes_indexed(),
                              response.seconds()};
}

core::StatusOr<MapChanges> ExomapClient::GetChanges(int64_t version) {
  auto context = MakeContext(options_.admin_timeout);
  v1::GetChangesRequest request;
  request.set_version(version);
  v1::GetChangesResponse response;
  grpc::Status status = maps_->rpc->GetChanges(context.get(), request, &response);
  if (!status.ok()) return api::FromGrpcStatus(status);
  return MapChanges{response.version(), response.resolution(),
                    PointsFromXyz(response.removed_xyz()), PointsFromXyz(response.added_xyz())};
}

core::StatusOr<ExportedMap> ExomapClient::ExportMap(MapExportFormat format,
                                                    const std::filesystem::path& file,
                                                    int64_t version) {
  auto context = MakeContext(options_.admin_timeout);
  v1::ExportMapRequest request;
  request.set_format(format == MapExportFormat::kOctomapBt ? v1::EXPORT_FORMAT_OCTOMAP_BT
                                                           : v1::EXPORT_FORMAT_CLOUD_PLY);
  request.set_version(version);
  ExportedMap result;
  core::Status written = core::WriteFileWhole(file, [&](std::ostream& out) {
    auto reader = maps_->rpc->ExportMap(context.get(), request);
    v1::MapChunk chunk;
    while (reader->Read(&chunk)) {
      result.version = chunk.version();
      out.write(chunk.data().data(), static_cast<std::streamsize>(chunk.data().size()));
      result.bytes += static_cast<int64_t>(chunk.data().size());
    }
    return api::FromGrpcStatus(reader->Finish());
  });
  if (!written.ok()) return written;
  return result;
}

}  // namespace exomap::client
