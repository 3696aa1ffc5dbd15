#pragma once
// One keyframe of a Localize or TrackSession query, as an application holds it (no generated
// headers); api/localization_convert.h puts it on the wire.

#include <optional>
#include <string>

#include "core/session/session.h"

namespace exomap::api {

// One keyframe as the exoskeleton sees it: encoded PNGs and its odometry pose.
struct LocalizeKeyframe {
  std::string color_png;  // required, 8-bit, undistorted
  std::string depth_png;  // optional
  std::string right_png;  // optional
  std::optional<core::Pose> T_odom_base;  // required for several keyframes and for tracking
  double timestamp = 0;
};

}  // namespace exomap::api
