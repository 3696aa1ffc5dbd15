#include "sim/mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "sim/ground_truth.h"

namespace exomap::sim {
namespace {

using Eigen::Vector3f;

constexpr double kSpacing = 0.01;

// A box that holds every world used here.
Eigen::AlignedBox3f Everywhere() {
  return Eigen::AlignedBox3f(Vector3f::Constant(-100), Vector3f::Constant(100));
}

// One 4 x 3 m room, floor at z = 0, ceiling at z = 2.6, nothing else.
World BareRoom() {
  return *ParseWorldYaml(R"(name: bare
rooms:
  - {name: r, label: r, floor: [[0, 0], [4, 0], [4, 3], [0, 3]], ceiling_z: 2.6}
)",
                         "bare room");
}

// Every kind of surface the mesh has: floor and ceiling, walls with a door and a window
// (wall tops, lintel undersides, jambs, end caps), a box on the floor, a raised box (its
// underside), a table (top, underside, legs), a cylinder, a ramp and a staircase.
World EveryKindOfSurface() {
  return *ParseWorldYaml(R"(name: every kind
rooms:
  - {name: r, label: r, floor: [[0, 0], [6, 0], [6, 5], [0, 5]], ceiling_z: 2.6}
walls:
  - {from: [0, 0], to: [6, 0], thickness: 0.2}
  - {from: [6, 0], to: [6, 5], openings: [{start: 1.0, end: 2.0, top: 2.1},
                                          {start: 3.0, end: 4.2, bottom: 0.9, top: 1.8}]}
objects:
  - {name: crate, kind: box, position: [1.5, 1.2, 0], yaw_deg: 30, size: [0.6, 0.4, 0.8]}
  - {name: shelf, kind: box, position: [4.0, 4.5, 1.2], size: [1.0, 0.3, 0.4]}
  - {name: table, kind: table, position: [3.0, 2.5, 0], size: [1.2, 0.8, 0.75]}
  - {name: bin, kind: cylinder, position: [5.0, 1.0, 0], size: [0.4, 0.4, 0.6]}
ramps:
  - {name: ramp, from: [1.0, 3.5], to: [3.0, 3.5], width: 1.0, z_from: 0.0, z_to: 0.3}
  - {name: stairs, from: [4.5, 2.0], to: [4.5, 3.5], width: 0.8, z_from: 0.0, z_to: 0.45, steps: 3}
)",
                         "every kind");
}

// Number of points whose z lies within 0.1 mm of `z`.
size_t CountAtHeight(const std::vector<Vector3f>& points, float z) {
  size_t n = 0;
  for (const auto& p : points) n += std::abs(p.z() - z) < 1e-4f ? 1 : 0;
  return n;
}

// Distance from p to triangle a b c (to its plane when p projects inside it, else to the
// nearest edge).
double DistanceToTriangle(const Vector3f& p, const Vector3f& a, const Vector3f& b,
                          const Vector3f& c) {
  const Eigen::Vector3d A = a.cast<double>(), B = b.cast<double>(), C = c.cast<double>();
  const Eigen::Vector3d P = p.cast<double>();
  const Eigen::Vector3d n = (B - A).cross(C - A).normalized();
  const Eigen::Vector3d q = P - n * n.dot(P - A);  // projection onto the plane
  auto inside_edge = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    return (v - u).cross(q - u).dot(n) >= -1e-9;
  };
  if (inside_edge(A, B) && inside_edge(B, C) && inside_edge(C, A)) return std::abs(n.dot(P - A));
  auto to_segment = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    const double t = std::clamp((P - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
    return (P - (u + t * (v - u))).norm();
  };
  return std::min({to_segment(A, B), to_segment(B, C), to_segment(C, A)});
}

TEST(SampleSurfaces, CeilingIsSampledAtCeilingHeightAtTheGridDensity) {
  const auto points = SampleSurfaces(BuildMesh(BareRoom()), kSpacing, Everywhere());
  const double expected = 4.0 * 3.0 / (kSpacing * kSpacing);  // 120,000 per surface
  const size_t ceiling = CountAtHeight(points, 2.6f), floor = CountAtHeight(points, 0.0f);
  EXPECT_NEAR(static_cast<double>(ceiling), expected, 0.1 * expected);
  EXPECT_NEAR(static_cast<double>(floor), expected, 0.1 * expected);
  EXPECT_EQ(ceiling + floor, points.size()) << "points off both the floor and the ceiling";
}

TEST(SampleSurfaces, GroundTruthBoundsKeepTheCeiling) {
  const World w = BareRoom();
  Trajectory walk(2);
  walk[0].pose.translation = Eigen::Vector3d(1.0, 1.0, 0.9);
  walk[1].pose.translation = Eigen::Vector3d(3.0, 2.0, 0.9);
  const auto points = SampleSurfaces(BuildMesh(w), kSpacing, GroundTruthBounds(w, walk, 2.0));
  EXPECT_NEAR(static_cast<double>(CountAtHeight(points, 2.6f)), 120000.0, 12000.0);
}

// Every triangle of every kind of surface yields about area / spacing^2 samples (give or
// take the grid points along its perimeter), all on the triangle itself.
TEST(SampleSurfaces, EveryTriangleIsSampledOnItselfAtTheGridDensity) {
  const Mesh mesh = BuildMesh(EveryKindOfSurface());
  ASSERT_GT(mesh.triangles.size(), 100u);
  double total_area = 0;
  size_t total_samples = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    Mesh one;
    for (int k = 0; k < 3; ++k) one.vertices.push_back(mesh.vertices[mesh.triangles[t][k]]);
    one.triangles.emplace_back(0, 1, 2);
    one.faces.push_back(mesh.faces[t]);
    const Vector3f &a = one.vertices[0], &b = one.vertices[1], &c = one.vertices[2];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const double perimeter = (b - a).norm() + (c - b).norm() + (a - c).norm();
    const auto samples = SampleSurfaces(one, kSpacing, Everywhere());
    const double expected = area / (kSpacing * kSpacing);
    const double slack = 0.1 * expected + perimeter / kSpacing + 1;
    const std::string what = "triangle " + std::to_string(t) + " (normal " +
                             std::to_string(one.faces[0].normal.x()) + " " +
                             std::to_string(one.faces[0].normal.y()) + " " +
                             std::to_string(one.faces[0].normal.z()) + ", z " +
                             std::to_string(a.z()) + ".." + std::to_string(c.z()) + ")";
    EXPECT_NEAR(static_cast<double>(samples.size()), expected, slack) << what;
    double worst = 0;
    for (const auto& p : samples) worst = std::max(worst, DistanceToTriangle(p, a, b, c));
    EXPECT_LT(worst, 1e-4) << what << ": a sample lies off its triangle";
    total_area += area;
    total_samples += samples.size();
  }
  const double expected_total = total_area / (kSpacing * kSpacing);
  EXPECT_NEAR(static_cast<double>(total_samples), expected_total, 0.1 * expected_total);
}

}  // namespace
}  // namespace exomap::sim
