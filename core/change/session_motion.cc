// Which merged sessions an optimisation moved enough to need their octrees rebuilt.

#include <cstdint>
#include <limits>
#include <set>

#include "core/change/change_detection.h"

namespace exomap::core::change {
namespace {

bool PoseMoved(const Pose& a, const Pose& b, const MoveTolerance& tolerance) {
  const double shift = (a.translation - b.translation).norm();
  const double angle = a.rotation.angularDistance(b.rotation);
  return shift + angle * tolerance.lever_arm > tolerance.distance;
}

// True when some vertex of `session` moved, appeared or disappeared between the states.
bool SessionMoved(const std::string& session, const MapState& before, const MapState& after,
                  const MoveTolerance& tolerance) {
  const MapVertexKey first{session, std::numeric_limits<int64_t>::min()};
  auto b = before.poses.lower_bound(first);
  auto a = after.poses.lower_bound(first);
  const auto in_session = [&](auto it, const auto& poses) {
    return it != poses.end() && it->first.first == session;
  };
  while (in_session(b, before.poses) || in_session(a, after.poses)) {
    if (!in_session(b, before.poses) || !in_session(a, after.poses)) return true;
    if (a->first != b->first) return true;
    if (PoseMoved(a->second, b->second, tolerance)) return true;
    ++a;
    ++b;
  }
  return false;
}

}  // namespace

std::vector<std::string> SessionsMoved(const MapState& before, const MapState& after,
                                       const MoveTolerance& tolerance) {
  const std::set<std::string> earlier(before.sessions.begin(), before.sessions.end());
  std::vector<std::string> moved;
  for (const auto& session : after.sessions) {
    if (earlier.count(session) && SessionMoved(session, before, after, tolerance))
      moved.push_back(session);
  }
  return moved;
}

}  // namespace exomap::core::change
