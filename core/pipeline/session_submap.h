#pragma once
// A session's volumetric submap: its octree (OctoMap, rays from the camera, the walked body
// carved free) in the map frame of the poses it was built at, kept with those poses. It is
// built once from the session's keyframe clouds, stored with the session
// (SessionStore::PutSubmap), and re-placed by a rigid correction when a later merge moves
// the session (core/change/submap_placement.h).

#include <octomap/OcTree.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "core/change/body_carving.h"
#include "core/change/change_detection.h"
#include "core/common/status.h"
#include "core/session/session.h"
#include "core/store/session_store.h"

namespace exomap::core::pipeline {

// How a session's clouds become its octree.
struct SubmapBuildOptions {
  change::OctreeOptions octree;
  change::BodyCarving carving;  // the walker's swept body is free space
};

struct SessionSubmap {
  std::map<int64_t, Pose> poses;  // T_map_base of every vertex the tree was made at
  std::shared_ptr<const octomap::OcTree> tree;
  // Bytes it holds in memory (OctoMap's own estimate of the tree, and the poses).
  size_t MemoryBytes() const;
};

// Casts the rays of every keyframe cloud of `session_id` placed at `poses` (vertices
// without a cloud add nothing) on up to `workers` threads, then carves the walked body
// free. The tree does not depend on the number of workers.
StatusOr<SessionSubmap> BuildSessionSubmap(SessionStore& store, const std::string& session_id,
                                           const std::map<int64_t, Pose>& poses,
                                           const SubmapBuildOptions& options, int workers = 1);

// The common blob header ("EXSM", version 2; core/common/blob_header.h), then the poses
// and the tree's .ot bytes. DeserializeSubmap also reads version 1 of earlier releases.
std::string SerializeSubmap(const SessionSubmap& submap);
// Parses SerializeSubmap's bytes; kDataLoss when they are damaged or not a submap.
StatusOr<SessionSubmap> DeserializeSubmap(std::string_view bytes);

}  // namespace exomap::core::pipeline
