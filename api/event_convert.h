#pragma once
// proto <-> api of the two event streams: MergeProgress (WatchSession) and MapEvent
// (WatchMap).

#include "api/events.h"
#include "exomap/v1/navigation.pb.h"
#include "exomap/v1/session_service.pb.h"

namespace exomap::api {

// core/api -> proto; total.
void ToProto(const MergeProgress& in, v1::MergeProgress* out);
void ToProto(const MapEvent& in, v1::MapEvent* out);

// proto -> api; an unset or unknown stage or kind reads as api/session_convert.h and
// api/navigation_convert.h say (kQueued, kCurrent).
MergeProgress FromProto(const v1::MergeProgress& in);
MapEvent FromProto(const v1::MapEvent& in);

}  // namespace exomap::api
