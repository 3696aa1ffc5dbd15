#include "core/pipeline/session_submap.h"

#include <vector>

#include "core/common/blob_header.h"
#include "core/recognition/byte_io.h"
#include "core/store/cloud_blob.h"

namespace exomap::core::pipeline {
namespace {

using recognition::ByteReader;
using recognition::ByteWriter;

// Format 2: a blob header, then the body. Format 1 (earlier releases): "EXSM", format 1, the
// same body and a CRC-32 trailer over all of it; still read.
constexpr BlobFormat kSubmapBlob{"submap", "EXSM", 2};
constexpr uint32_t kTrailerFormat = 1;

void PutPose(ByteWriter& out, const Pose& pose) {
  for (int i = 0; i < 3; ++i) out.Put(pose.translation[i]);
  for (int i = 0; i < 4; ++i) out.Put(pose.rotation.coeffs()[i]);  // x, y, z, w
}

bool GetPose(ByteReader& in, Pose* pose) {
  for (int i = 0; i < 3; ++i) {
    if (!in.Get(&pose->translation[i])) return false;
  }
  for (int i = 0; i < 4; ++i) {
    if (!in.Get(&pose->rotation.coeffs()[i])) return false;
  }
  return true;
}

}  // namespace

size_t SessionSubmap::MemoryBytes() const {
  const size_t pose_bytes = poses.size() * (sizeof(Pose) + sizeof(int64_t) + 32);
  return pose_bytes + (tree ? tree->memoryUsage() : 0);
}

StatusOr<SessionSubmap> BuildSessionSubmap(SessionStore& store, const std::string& session_id,
                                           const std::map<int64_t, Pose>& poses,
                                           const SubmapBuildOptions& options, int workers) {
  StatusOr<SessionHeader> header = store.GetSessionHeader(session_id);
  if (!header.ok()) return header.status();
  std::vector<change::PlacedScan> scans;
  for (const auto& [vertex_id, pose] : poses) {
    auto blob = store.GetBlob(session_id, vertex_id, BlobKind::kCloud);
    if (blob.status().code() == StatusCode::kNotFound) continue;  // no cloud at this keyframe
    if (!blob.ok()) return blob.status();
    StatusOr<std::vector<Eigen::Vector3f>> cloud = DecodeCloudBlob(**blob);
    if (!cloud.ok()) return cloud.status();
    scans.push_back(change::PlaceKeyframeScan(pose, header->camera.T_base_camera, *cloud));
  }
  StatusOr<std::unique_ptr<octomap::OcTree>> tree =
      change::BuildSessionOctree(scans, options.octree, workers);
  if (!tree.ok()) return tree.status();
  std::vector<Eigen::Vector3d> walked;
  for (const auto& [vertex_id, pose] : poses) walked.push_back(pose.translation);
  change::CarveWalkedVolume(**tree, walked, options.carving);
  SessionSubmap submap;
  submap.poses = poses;
  submap.tree = std::move(tree).value();
  return submap;
}

std::string SerializeSubmap(const SessionSubmap& submap) {
  std::string bytes;
  ByteWriter out(&bytes);
  out.Put(static_cast<uint64_t>(submap.poses.size()));
  for (const auto& [vertex_id, pose] : submap.poses) {
    out.Put(vertex_id);
    PutPose(out, pose);
  }
  const std::string tree = submap.tree ? change::SerializeOctree(*submap.tree) : std::string();
  out.Put(static_cast<uint64_t>(tree.size()));
  out.PutBytes(tree.data(), tree.size());
  return WrapBlob(kSubmapBlob, bytes);
}

StatusOr<SessionSubmap> DeserializeSubmap(std::string_view bytes) {
  StatusOr<std::string_view> body =
      BlobBody(kSubmapBlob, bytes, kTrailerFormat, HeaderlessLayout::kCrc32Trailer);
  if (!body.ok()) return body.status();
  ByteReader in(*body);
  uint64_t count = 0;
  if (!in.Get(&count)) return DataLoss("submap: pose count is cut short");
  if (count > in.remaining() / (sizeof(int64_t) + 7 * sizeof(double))) {
    return DataLoss("submap names more poses than it holds");
  }
  SessionSubmap submap;
  for (uint64_t i = 0; i < count; ++i) {
    int64_t vertex_id = 0;
    Pose pose;
    if (!in.Get(&vertex_id) || !GetPose(in, &pose)) return DataLoss("submap poses are cut short");
    submap.poses.emplace(vertex_id, pose);
  }
  uint64_t tree_size = 0;
  if (!in.Get(&tree_size) || tree_size != in.remaining()) {
    return DataLoss("submap octree bytes are cut short");
  }
  std::string tree(tree_size, '\0');
  in.GetBytes(tree.data(), tree_size);
  StatusOr<std::unique_ptr<octomap::OcTree>> parsed = change::DeserializeOctree(tree);
  if (!parsed.ok()) return DataLoss("submap octree: " + parsed.status().message());
  submap.tree = std::move(parsed).value();
  return submap;
}

}  // namespace exomap::core::pipeline
