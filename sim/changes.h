#pragma once
// Change lists: furniture and obstacles added, removed or moved between walks, and the
// ground-truth points of the surfaces that changed.
//
// Change file (YAML):
//   changes:
//     - {op: add, object: {name: box9, kind: box, position: [x, y, 0], size: [...]}}
//     - {op: remove, name: chair2}
//     - {op: move, name: table1, position: [x, y, 0], yaw_deg: 30}   # either field optional

#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "sim/world.h"

namespace exomap::sim {

// One edit of a world's objects.
struct Change {
  std::string op;                           // "add", "remove" or "move"
  Object object;                            // add: the new object
  std::string name;                         // remove, move: the object's name
  std::optional<Eigen::Vector3d> position;  // move: new position
  std::optional<double> yaw;                // move: new yaw, radians
};

// Reads a change file; errors name the file and the entry.
core::StatusOr<std::vector<Change>> LoadChangesYaml(const std::filesystem::path& path);

// Returns the world after the changes, in order; fails naming an unknown object or a
// duplicate name.
core::StatusOr<World> ApplyChanges(const World& world, const std::vector<Change>& changes);

// Label values in changes.ply.
inline constexpr int32_t kChangeAdded = 1;
inline constexpr int32_t kChangeRemoved = 2;

// Points (spacing metres, inside bounds) of object surfaces present in `after` but not in
// `before` (label kChangeAdded) and present before but not after (kChangeRemoved). An
// object whose pose, size or kind changed counts as removed from its old place and added.
// Samples within one spacing of a surface of the other world are left out: a moved object's
// overlap with its old place, or a face against a wall, did not change.
struct ChangeCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<int32_t> labels;
};
ChangeCloud ChangedSurfaces(const World& before, const World& after, double spacing,
                            const Eigen::AlignedBox3f& bounds);

}  // namespace exomap::sim
