#pragma once
// A TF tree built from tf2_msgs/TFMessage (/tf and /tf_static): look up one frame's pose in
// another at a time, interpolating each dynamic link (linear translation, slerp rotation).

#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>

#include "core/common/status.h"
#include "import/ros_messages.h"

namespace exomap::import {

class TfBuffer {
 public:
  // Adds every transform of the message (child's pose in parent at its header stamp).
  void Add(const RosTfMessage& message, bool is_static);

  // T_target_source at t_ns: the source frame's pose in the target frame. Errors name the
  // frames and why (unknown frame, not connected, t outside a link's recorded span by more
  // than `tolerance_ns`).
  core::StatusOr<Eigen::Isometry3d> Lookup(const std::string& target, const std::string& source,
                                           int64_t t_ns, int64_t tolerance_ns = 50000000) const;

  // The (first, last) stamp of the dynamic link parent->child, or nullopt.
  std::optional<std::pair<int64_t, int64_t>> Span(const std::string& child) const;

  bool Has(const std::string& frame) const;

 private:
  struct Link {
    std::string parent;
    bool is_static = false;
    std::map<int64_t, RosTransform> samples;  // stamp -> T_parent_child
  };
  // T_parent_child of `child`'s link at t.
  core::StatusOr<Eigen::Isometry3d> LinkAt(const std::string& child, const Link& link, int64_t t,
                                           int64_t tolerance_ns) const;
  // T_root_frame and the frames from `frame` up to the root.
  core::StatusOr<Eigen::Isometry3d> ToRoot(const std::string& frame, int64_t t,
                                           int64_t tolerance_ns, std::string* root) const;

  std::map<std::string, Link> links_;  // by child frame
};

// Interpolates between two poses (fraction in [0, 1]).
Eigen::Isometry3d Interpolate(const RosTransform& a, const RosTransform& b, double fraction);

}  // namespace exomap::import
