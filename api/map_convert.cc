#include "api/map_convert.h"

#include <algorithm>

#include "api/session_convert.h"

namespace exomap::api {

void ToProto(const core::InterSessionEdge& in, v1::MapEdge* out) {
  out->set_from_session(in.from_session);
  out->set_from_vertex(in.from_vertex);
  out->set_to_session(in.to_session);
  out->set_to_vertex(in.to_vertex);
  ToProto(in.T_from_to, out->mutable_t_from_to());
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) out->add_information(in.information(r, c));
  }
}

core::StatusOr<core::InterSessionEdge> FromProto(const v1::MapEdge& in) {
  if (in.information_size() != 36) {
    return core::InvalidArgument("map edge " + in.from_session() + "/" +
                                 std::to_string(in.from_vertex()) + " -> " + in.to_session() +
                                 "/" + std::to_string(in.to_vertex()) + ": information has " +
                                 std::to_string(in.information_size()) + " values, not 36");
  }
  core::InterSessionEdge edge;
  edge.from_session = in.from_session();
  edge.from_vertex = in.from_vertex();
  edge.to_session = in.to_session();
  edge.to_vertex = in.to_vertex();
  edge.T_from_to = FromProto(in.t_from_to());
  for (int i = 0; i < 36; ++i) edge.information(i / 6, i % 6) = in.information(i);
  return edge;
}

void ToProto(const core::MapVersionInfo& in, v1::MapVersion* out) {
  out->set_version(in.version);
  out->set_parent(in.parent);
  out->set_merged_session(in.merged_session);
  out->set_created_at_ms(in.created_at_ms);
  out->set_session_count(in.session_count);
  out->set_vertex_count(in.vertex_count);
  out->set_is_head(in.is_head);
  out->set_active(in.active);
  out->set_has_octree(std::count(in.blob_names.begin(), in.blob_names.end(),
                                 core::kLifelongOctreeBlob) > 0);
}

core::MapVersionInfo FromProto(const v1::MapVersion& in, bool* has_octree) {
  core::MapVersionInfo out;
  out.version = in.version();
  out.parent = in.parent();
  out.merged_session = in.merged_session();
  out.created_at_ms = in.created_at_ms();
  out.session_count = in.session_count();
  out.vertex_count = in.vertex_count();
  out.is_head = in.is_head();
  out.active = in.active();
  if (has_octree != nullptr) *has_octree = in.has_octree();
  return out;
}

}  // namespace exomap::api
