#pragma once
// A world as textured triangles (for ray casting) and as surface samples (for ground truth).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "sim/world.h"

namespace exomap::sim {

// The surface a triangle belongs to: texture and a planar frame (u, v in metres).
struct Face {
  int texture = -1;  // index into World::textures; -1 = plain grey
  int object = -1;   // index into World::objects; -1 = structure (room, wall, ramp)
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();
  Eigen::Vector3f u = Eigen::Vector3f::UnitX();
  Eigen::Vector3f v = Eigen::Vector3f::UnitY();
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  // outward
  // Tells surfaces apart for texturing (texture.h): a hash of the surface's plane and
  // origin, for objects of the object's name and the plane in the object's frame, so that
  // an unchanged (or only moved) surface keeps its look across worlds.
  uint32_t surface_key = 0;
};

// Triangles with one Face per triangle.
struct Mesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices
  std::vector<Face> faces;                 // same length as triangles
};

// Returns the triangles of every surface of a (valid) world: floors, ceilings, walls with
// their openings, objects, ramps and steps. Walls extend thickness/2 past both ends.
Mesh BuildMesh(const World& world);

// Appends the triangles of one object (as BuildMesh does for world.objects[object_index]).
void AppendObjectMesh(const World& world, const Object& object, int object_index, Mesh* mesh);

// Returns points on the mesh's surfaces on a grid of `spacing` metres in each surface's
// (u, v) frame, about area / spacing^2 per triangle, each on its triangle (floors, ceilings,
// wall faces and tops, object tops and undersides, ramps, steps alike), keeping those
// inside `bounds`. Deterministic order.
std::vector<Eigen::Vector3f> SampleSurfaces(const Mesh& mesh, double spacing,
                                            const Eigen::AlignedBox3f& bounds);

// Height of the walkable surface at (x, y): a ramp or step under it, else the first room
// with a floor containing it, else 0.
double GroundHeight(const World& world, const Eigen::Vector2d& xy);

}  // namespace exomap::sim
