#pragma once
// proto <-> core of the map's own records: the edges merges added (GetTrajectory) and the map
// versions (ListVersions).

#include "core/common/status.h"
#include "core/store/map_store.h"
#include "exomap/v1/admin_service.pb.h"
#include "exomap/v1/map_service.pb.h"

namespace exomap::api {

// A merge-made edge; the 6x6 information as 36 row-major values (`inliers` is not sent).
void ToProto(const core::InterSessionEdge& in, v1::MapEdge* out);
// kInvalidArgument when the information does not have 36 values.
core::StatusOr<core::InterSessionEdge> FromProto(const v1::MapEdge& in);

// A map version; has_octree says whether its lifelong octree blob is stored (blob_names is
// not sent, so it stays empty on the way back, and `has_octree` receives it).
void ToProto(const core::MapVersionInfo& in, v1::MapVersion* out);
core::MapVersionInfo FromProto(const v1::MapVersion& in, bool* has_octree);

}  // namespace exomap::api
