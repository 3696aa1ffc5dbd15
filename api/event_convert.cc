#include "api/event_convert.h"

#include "api/navigation_convert.h"
#include "api/session_convert.h"

namespace exomap::api {

void ToProto(const MergeProgress& in, v1::MergeProgress* out) {
  out->set_session_id(in.session_id);
  out->set_merge_stage(ToProto(in.stage));
  out->set_fraction(in.fraction);
  out->set_state(ToProto(in.state));
  out->set_reason(in.reason);
  out->set_keyframes_done(in.keyframes_done);
  out->set_candidates(in.candidates);
  out->set_inter_session_edges(in.inter_session_edges);
  out->set_map_version(in.map_version);
  out->set_done(in.done);
}

MergeProgress FromProto(const v1::MergeProgress& in) {
  MergeProgress out;
  out.session_id = in.session_id();
  out.stage = FromProto(in.merge_stage());
  out.fraction = in.fraction();
  out.state = FromProto(in.state());
  out.reason = in.reason();
  out.keyframes_done = in.keyframes_done();
  out.candidates = in.candidates();
  out.inter_session_edges = in.inter_session_edges();
  out.map_version = in.map_version();
  out.done = in.done();
  return out;
}

void ToProto(const MapEvent& in, v1::MapEvent* out) {
  out->set_sequence(in.sequence);
  out->set_version(in.version);
  out->set_event_kind(ToProto(in.kind));
  out->set_session_id(in.session_id);
  out->clear_changed_regions();
  for (const auto& [min, max] : in.changed_regions) {
    *out->add_changed_regions() = ToRegionProto(min, max);
  }
}

MapEvent FromProto(const v1::MapEvent& in) {
  MapEvent out;
  out.sequence = in.sequence();
  out.version = in.version();
  out.kind = FromProto(in.event_kind());
  out.session_id = in.session_id();
  for (const v1::Region& r : in.changed_regions()) {
    out.changed_regions.push_back({{r.min_x(), r.min_y()}, {r.max_x(), r.max_y()}});
  }
  return out;
}

}  // namespace exomap::api
