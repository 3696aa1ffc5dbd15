#include "server/handlers/map_export_handlers.h"

#include <octomap/OcTree.h>

#include <algorithm>

#include "core/change/change_detection.h"
#include "core/io/ply.h"
#include "server/grpc_status.h"

namespace exomap::server {
namespace {

constexpr size_t kChunkBytes = 1 << 20;  // 1 MiB

grpc::Status Error(grpc::StatusCode code, const std::string& message) {
  return grpc::Status(code, message);
}

// "versions 1–3 exist" (or the list, when some were deleted) for NOT_FOUND messages.
std::string DescribeVersions(const std::vector<core::MapVersionInfo>& versions) {
  if (versions.empty()) return "no version exists yet";
  const int64_t first = versions.front().version, last = versions.back().version;
  if (last - first + 1 == static_cast<int64_t>(versions.size())) {
    if (first == last) return "only version " + std::to_string(first) + " exists";
    return "versions " + std::to_string(first) + "\u2013" + std::to_string(last) + " exist";
  }
  std::string list;
  for (const core::MapVersionInfo& v : versions) {
    list += (list.empty() ? "" : ", ") + std::to_string(v.version);
  }
  return "versions " + list + " exist";
}

// The stored version `requested` names (0: the head), or an actionable error.
grpc::Status ResolveVersion(ServiceContext& ctx, int64_t requested, int64_t* version) {
  if (requested < 0) {
    return Error(grpc::StatusCode::INVALID_ARGUMENT,
                 "version must be positive, or 0 for the head; got " + std::to_string(requested));
  }
  core::StatusOr<std::vector<core::MapVersionInfo>> versions = ctx.maps->ListVersions();
  if (!versions.ok()) return ToGrpcStatus(versions.status());
  for (const core::MapVersionInfo& v : *versions) {
    if ((requested == 0 && v.is_head) || v.version == requested) {
      *version = v.version;
      return grpc::Status::OK;
    }
  }
  if (requested == 0) {
    return Error(grpc::StatusCode::FAILED_PRECONDITION,
                 "the map is empty (nothing merged, or rolled back to version 0); upload a "
                 "session first");
  }
  return Error(grpc::StatusCode::NOT_FOUND, "no map version " + std::to_string(requested) + "; " +
                                                DescribeVersions(*versions));
}

// Parses one octree blob of a version; FAILED_PRECONDITION when the version has none.
grpc::Status LoadOctree(ServiceContext& ctx, int64_t version, const char* blob_name,
                        std::unique_ptr<octomap::OcTree>* tree) {
  core::StatusOr<std::string> bytes = ctx.maps->GetVersionBlob(version, blob_name);
  if (bytes.status().code() == core::StatusCode::kNotFound) {
    return Error(grpc::StatusCode::FAILED_PRECONDITION,
                 "map version " + std::to_string(version) +
                     " has no octree (merged before change detection existed)");
  }
  if (!bytes.ok()) return ToGrpcStatus(bytes.status());
  core::StatusOr<std::unique_ptr<octomap::OcTree>> parsed = core::change::DeserializeOctree(*bytes);
  if (!parsed.ok()) {
    return Error(grpc::StatusCode::DATA_LOSS, "the " + std::string(blob_name) +
                                                  " of map version " + std::to_string(version) +
                                                  " does not parse: " + parsed.status().message());
  }
  *tree = std::move(parsed).value();
  return grpc::Status::OK;
}

void AppendXyz(const std::vector<Eigen::Vector3f>& points,
               google::protobuf::RepeatedField<float>* out) {
  out->Reserve(static_cast<int>(points.size() * 3));
  for (const Eigen::Vector3f& p : points) {
    out->Add(p.x());
    out->Add(p.y());
    out->Add(p.z());
  }
}

}  // namespace

grpc::Status HandleGetChanges(ServiceContext& ctx, const v1::GetChangesRequest& request,
                              v1::GetChangesResponse* response) {
  int64_t version = 0;
  if (grpc::Status s = ResolveVersion(ctx, request.version(), &version); !s.ok()) return s;
  std::unique_ptr<octomap::OcTree> removed, added;
  if (grpc::Status s = LoadOctree(ctx, version, core::kRemovedOctreeBlob, &removed); !s.ok()) {
    return s;
  }
  if (grpc::Status s = LoadOctree(ctx, version, core::kAddedOctreeBlob, &added); !s.ok()) return s;
  response->set_version(version);
  response->set_resolution(added->getResolution());
  AppendXyz(core::change::OccupiedVoxelCenters(*removed), response->mutable_removed_xyz());
  AppendXyz(core::change::OccupiedVoxelCenters(*added), response->mutable_added_xyz());
  return grpc::Status::OK;
}

grpc::Status HandleExportMap(ServiceContext& ctx, grpc::ServerContext* rpc,
                             const v1::ExportMapRequest& request,
                             grpc::ServerWriter<v1::MapChunk>* writer) {
  if (request.format() != v1::EXPORT_FORMAT_OCTOMAP_BT &&
      request.format() != v1::EXPORT_FORMAT_CLOUD_PLY) {
    return Error(grpc::StatusCode::INVALID_ARGUMENT,
                 "choose an export format: EXPORT_FORMAT_OCTOMAP_BT or EXPORT_FORMAT_CLOUD_PLY");
  }
  int64_t version = 0;
  if (grpc::Status s = ResolveVersion(ctx, request.version(), &version); !s.ok()) return s;
  std::unique_ptr<octomap::OcTree> lifelong;
  if (grpc::Status s = LoadOctree(ctx, version, core::kLifelongOctreeBlob, &lifelong); !s.ok()) {
    return s;
  }
  const std::string file = request.format() == v1::EXPORT_FORMAT_OCTOMAP_BT
                               ? core::change::ExportBinaryOctree(*lifelong)
                               : core::EncodePly(core::change::OccupiedVoxelCenters(*lifelong));
  lifelong.reset();
  v1::MapChunk chunk;
  chunk.set_version(version);
  chunk.set_total_bytes(static_cast<int64_t>(file.size()));
  size_t offset = 0;
  do {  // an empty file still sends one chunk, so the client learns the version
    const size_t n = std::min(kChunkBytes, file.size() - offset);
    chunk.set_data(file.data() + offset, n);
    if (rpc->IsCancelled() || !writer->Write(chunk)) {
      return Error(grpc::StatusCode::CANCELLED, "the client went away during the export");
    }
    offset += n;
  } while (offset < file.size());
  return grpc::Status::OK;
}

}  // namespace exomap::server
