#include "sim/ground_truth.h"

#include <algorithm>

#include "core/io/ply.h"
#include "sim/changes.h"
#include "sim/mesh.h"

namespace exomap::sim {

Eigen::AlignedBox3f GroundTruthBounds(const World& world, const Trajectory& trajectory,
                                      double margin) {
  Eigen::AlignedBox2d xy;
  for (const auto& s : trajectory) xy.extend(s.pose.translation.head<2>());
  double z_lo = 0, z_hi = 0;
  for (const auto& r : world.rooms) {
    z_lo = std::min(z_lo, r.floor_z);
    z_hi = std::max(z_hi, r.ceiling_z);
  }
  for (const auto& w : world.walls) z_hi = std::max(z_hi, w.base_z + w.height);
  for (const auto& o : world.objects) z_hi = std::max(z_hi, o.position.z() + o.size.z());
  for (const auto& r : world.ramps) {
    z_lo = std::min({z_lo, r.z_from, r.z_to});
    z_hi = std::max({z_hi, r.z_from, r.z_to});
  }
  const Eigen::Vector2d m(margin, margin);
  return Eigen::AlignedBox3f(Eigen::Vector3f((xy.min() - m).x(), (xy.min() - m).y(), z_lo - 0.05),
                             Eigen::Vector3f((xy.max() + m).x(), (xy.max() + m).y(), z_hi + 0.05));
}

core::Status WriteGroundTruth(const std::filesystem::path& dir, const SessionSimResult& result,
                              const World& before, const World& during,
                              const GroundTruthOptions& options) {
  const auto gt = dir / "ground_truth";
  std::error_code ec;
  std::filesystem::create_directories(gt, ec);
  if (ec) return core::NotFound("cannot create " + gt.string() + ": " + ec.message());
  EXOMAP_RETURN_IF_ERROR(core::WriteTumFile(gt / "poses.txt", result.ground_truth));
  const auto bounds = GroundTruthBounds(during, result.ground_truth, options.margin);
  const auto points = SampleSurfaces(BuildMesh(during), options.spacing, bounds);
  EXOMAP_RETURN_IF_ERROR(core::WritePly(gt / "world.ply", points));
  const ChangeCloud changes = ChangedSurfaces(before, during, options.spacing, bounds);
  // An empty label list would drop the label property: write it explicitly either way.
  return core::WritePly(gt / "changes.ply", changes.points, changes.labels);
}

}  // namespace exomap::sim
