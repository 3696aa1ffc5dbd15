#include "import/tf_buffer.h"

#include <set>

namespace exomap::import {

Eigen::Isometry3d Interpolate(const RosTransform& a, const RosTransform& b, double fraction) {
  RosTransform t;
  t.translation = a.translation + fraction * (b.translation - a.translation);
  t.rotation = a.rotation.slerp(fraction, b.rotation);
  return t.ToIsometry();
}

void TfBuffer::Add(const RosTfMessage& message, bool is_static) {
  for (const RosTransformStamped& t : message.transforms) {
    Link& link = links_[t.child_frame_id];
    link.parent = t.header.frame_id;
    link.is_static = link.is_static || is_static;
    if (link.is_static) link.samples.clear();
    link.samples[is_static ? 0 : t.header.StampNs()] = t.transform;
  }
}

bool TfBuffer::Has(const std::string& frame) const {
  if (links_.count(frame)) return true;
  for (const auto& [child, link] : links_) {
    if (link.parent == frame) return true;
  }
  return false;
}

std::optional<std::pair<int64_t, int64_t>> TfBuffer::Span(const std::string& child) const {
  auto it = links_.find(child);
  if (it == links_.end() || it->second.is_static || it->second.samples.empty()) return std::nullopt;
  return std::make_pair(it->second.samples.begin()->first, it->second.samples.rbegin()->first);
}

core::StatusOr<Eigen::Isometry3d> TfBuffer::LinkAt(const std::string& child, const Link& link,
                                                   int64_t t, int64_t tolerance_ns) const {
  if (link.is_static) return link.samples.begin()->second.ToIsometry();
  auto after = link.samples.lower_bound(t);
  if (after != link.samples.end() && after->first == t) return after->second.ToIsometry();
  if (after == link.samples.begin() || after == link.samples.end()) {
    const auto& nearest = after == link.samples.end() ? *link.samples.rbegin() : *after;
    if (std::llabs(nearest.first - t) <= tolerance_ns) return nearest.second.ToIsometry();
    return core::NotFound("tf " + link.parent + " -> " + child +
                          ": no transform near t=" + std::to_string(t) + " ns (recorded " +
                          std::to_string(link.samples.begin()->first) + " .. " +
                          std::to_string(link.samples.rbegin()->first) + ")");
  }
  auto before = std::prev(after);
  const double f = double(t - before->first) / double(after->first - before->first);
  return Interpolate(before->second, after->second, f);
}

core::StatusOr<Eigen::Isometry3d> TfBuffer::ToRoot(const std::string& frame, int64_t t,
                                                   int64_t tolerance_ns, std::string* root) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  std::string current = frame;
  std::set<std::string> seen;
  for (auto it = links_.find(current); it != links_.end(); it = links_.find(current)) {
    if (!seen.insert(current).second) return core::InvalidArgument("tf: a loop through " + current);
    auto link = LinkAt(current, it->second, t, tolerance_ns);
    if (!link.ok()) return link.status();
    T = *link * T;
    current = it->second.parent;
  }
  *root = current;
  return T;
}

core::StatusOr<Eigen::Isometry3d> TfBuffer::Lookup(const std::string& target,
                                                   const std::string& source, int64_t t_ns,
                                                   int64_t tolerance_ns) const {
  for (const std::string& f : {target, source}) {
    if (!Has(f)) return core::NotFound("tf: no frame '" + f + "' in /tf or /tf_static");
  }
  std::string root_target, root_source;
  auto T_rt = ToRoot(target, t_ns, tolerance_ns, &root_target);
  if (!T_rt.ok()) return T_rt.status();
  auto T_rs = ToRoot(source, t_ns, tolerance_ns, &root_source);
  if (!T_rs.ok()) return T_rs.status();
  if (root_target != root_source) {
    return core::NotFound("tf: frames '" + target + "' and '" + source +
                          "' are not connected (roots '" + root_target + "' and '" + root_source +
                          "')");
  }
  return T_rt->inverse() * *T_rs;
}

}  // namespace exomap::import
