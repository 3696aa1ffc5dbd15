#include "sim/mesh.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace exomap::sim {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::Vector3f;

int TextureIndex(const World& w, const std::string& id) {
  const Texture* t = FindTexture(w, id);
  return t == nullptr ? -1 : static_cast<int>(t - w.textures.data());
}

// Returns h with v mixed in (splitmix64 finaliser): deterministic on every platform.
uint64_t MixKey(uint64_t h, int64_t v) {
  uint64_t x = h ^ (static_cast<uint64_t>(v) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2));
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Returns a length in whole centimetres, rounding on a grid 3.7 mm off the round numbers,
// so that float noise on hand-written sizes (multiples of 5 mm) never changes the result.
int64_t QuantizeLength(double metres) {
  return static_cast<int64_t>(std::floor(metres * 100 + 0.37));
}

// Returns a key of the plane with unit `normal` at signed distance `offset` from the origin
// of the frame they are given in, mixed with `salt`; equal planes give equal keys.
uint32_t PlaneKey(uint64_t salt, const Vector3d& normal, double offset) {
  uint64_t h = salt;
  for (int k = 0; k < 3; ++k) h = MixKey(h, std::llround(normal[k] * 64));
  h = MixKey(h, QuantizeLength(offset));
  return static_cast<uint32_t>(h >> 32);
}

// The surface key of a structure face holding point `a`: its plane and its texture origin.
uint32_t StructureKey(const Face& f, const Vector3d& a) {
  uint64_t salt = 0x5EEDull;
  for (int k = 0; k < 3; ++k) salt = MixKey(salt, QuantizeLength(f.origin[k]));
  const Vector3d n = f.normal.cast<double>();
  return PlaneKey(salt, n, n.dot(a));
}

// Adds a triangle with an explicit surface frame (and the structure key of its plane).
void AddTri(Mesh* m, const Vector3d& a, const Vector3d& b, const Vector3d& c, const Face& f) {
  const int i = static_cast<int>(m->vertices.size());
  m->vertices.push_back(a.cast<float>());
  m->vertices.push_back(b.cast<float>());
  m->vertices.push_back(c.cast<float>());
  m->triangles.emplace_back(i, i + 1, i + 2);
  m->faces.push_back(f);
  m->faces.back().surface_key = StructureKey(f, a);
}

Face MakeFace(const Vector3d& origin, const Vector3d& normal, const Vector3d& u, int tex, int obj) {
  Face f;
  f.texture = tex;
  f.object = obj;
  f.origin = origin.cast<float>();
  f.normal = normal.normalized().cast<float>();
  f.u = u.normalized().cast<float>();
  f.v = f.normal.cross(f.u);
  return f;
}

// Adds the planar quad p0 p1 p2 p3 (counter-clockwise seen from outside), textured from
// `origin` with u along p0->p1 (or `u_dir` if given).
void AddQuad(Mesh* m, const Vector3d& p0, const Vector3d& p1, const Vector3d& p2,
             const Vector3d& p3, const Vector3d& origin, int tex, int obj) {
  const Vector3d n = (p1 - p0).cross(p3 - p0);
  if (n.norm() < 1e-12) return;
  Vector3d u = (p1 - p0);
  if (std::abs(n.normalized().z()) > 0.99) u = Vector3d::UnitX();  // horizontal: world axes
  const Face f = MakeFace(origin, n, u, tex, obj);
  AddTri(m, p0, p1, p2, f);
  AddTri(m, p0, p2, p3, f);
}

// An oriented box frame T (z up), x in [x0, x1], y in [y0, y1], z in [z0, z1] local.
struct BoxSpec {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  double x0, x1, y0, y1, z0, z1;
  bool top = true, bottom = true, xmin = true, xmax = true, ymin = true, ymax = true;
};

void AddBox(Mesh* m, const BoxSpec& b, const Vector3d& tex_origin_local, int tex, int obj) {
  auto P = [&](double x, double y, double z) { return Vector3d(b.T * Vector3d(x, y, z)); };
  const Vector3d o = b.T * tex_origin_local;
  if (b.top)
    AddQuad(m, P(b.x0, b.y0, b.z1), P(b.x1, b.y0, b.z1), P(b.x1, b.y1, b.z1), P(b.x0, b.y1, b.z1),
            o, tex, obj);
  if (b.bottom)
    AddQuad(m, P(b.x0, b.y0, b.z0), P(b.x0, b.y1, b.z0), P(b.x1, b.y1, b.z0), P(b.x1, b.y0, b.z0),
            o, tex, obj);
  if (b.ymin)
    AddQuad(m, P(b.x0, b.y0, b.z0), P(b.x1, b.y0, b.z0), P(b.x1, b.y0, b.z1), P(b.x0, b.y0, b.z1),
            o, tex, obj);
  if (b.ymax)
    AddQuad(m, P(b.x1, b.y1, b.z0), P(b.x0, b.y1, b.z0), P(b.x0, b.y1, b.z1), P(b.x1, b.y1, b.z1),
            o, tex, obj);
  if (b.xmin)
    AddQuad(m, P(b.x0, b.y1, b.z0), P(b.x0, b.y0, b.z0), P(b.x0, b.y0, b.z1), P(b.x0, b.y1, b.z1),
            o, tex, obj);
  if (b.xmax)
    AddQuad(m, P(b.x1, b.y0, b.z0), P(b.x1, b.y1, b.z0), P(b.x1, b.y1, b.z1), P(b.x1, b.y0, b.z1),
            o, tex, obj);
}

Eigen::Isometry3d PlanarFrame(const Vector2d& origin, double yaw, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Vector3d(origin.x(), origin.y(), z);
  T.linear() = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

// Ear clipping of a simple polygon (made counter-clockwise first).
std::vector<std::array<int, 3>> Triangulate(std::vector<Vector2d> p) {
  double area = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % p.size()];
    area += a.x() * b.y() - b.x() * a.y();
  }
  std::vector<int> idx(p.size());
  for (size_t i = 0; i < p.size(); ++i) idx[i] = static_cast<int>(i);
  if (area < 0) std::reverse(idx.begin(), idx.end());
  auto cross = [](const Vector2d& a, const Vector2d& b, const Vector2d& c) {
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  };
  std::vector<std::array<int, 3>> tris;
  int guard = 0;
  while (idx.size() > 3 && guard++ < 10000) {
    bool clipped = false;
    for (size_t i = 0; i < idx.size(); ++i) {
      const int a = idx[(i + idx.size() - 1) % idx.size()], b = idx[i],
                c = idx[(i + 1) % idx.size()];
      if (cross(p[a], p[b], p[c]) <= 1e-12) continue;
      bool inside = false;
      for (int k : idx) {
        if (k == a || k == b || k == c) continue;
        if (cross(p[a], p[b], p[k]) >= 0 && cross(p[b], p[c], p[k]) >= 0 &&
            cross(p[c], p[a], p[k]) >= 0) {
          inside = true;
          break;
        }
      }
      if (inside) continue;
      tris.push_back({a, b, c});
      idx.erase(idx.begin() + static_cast<long>(i));
      clipped = true;
      break;
    }
    if (!clipped) break;  // degenerate polygon: keep what we have
  }
  if (idx.size() == 3) tris.push_back({idx[0], idx[1], idx[2]});
  return tris;
}

void AddRoom(const World& w, const Room& r, Mesh* m) {
  const auto tris = Triangulate(r.floor);
  const int ft = TextureIndex(w, r.floor_texture), ct = TextureIndex(w, r.ceiling_texture);
  const Face floor = MakeFace(Vector3d::Zero(), Vector3d::UnitZ(), Vector3d::UnitX(), ft, -1);
  const Face ceil = MakeFace(Vector3d::Zero(), -Vector3d::UnitZ(), Vector3d::UnitX(), ct, -1);
  for (const auto& t : tris) {
    auto P = [&](int i, double z) { return Vector3d(r.floor[i].x(), r.floor[i].y(), z); };
    if (r.has_floor) AddTri(m, P(t[0], r.floor_z), P(t[1], r.floor_z), P(t[2], r.floor_z), floor);
    if (r.has_ceiling) {
      AddTri(m, P(t[0], r.ceiling_z), P(t[2], r.ceiling_z), P(t[1], r.ceiling_z), ceil);
    }
  }
}

// Solid z intervals of a wall over the length interval [x0, x1] (openings removed).
std::vector<std::pair<double, double>> SolidZ(const Wall& wl, double x0, double x1) {
  std::vector<std::pair<double, double>> solid = {{0.0, wl.height}};
  for (const auto& o : wl.openings) {
    if (o.start > x0 + 1e-9 || o.end < x1 - 1e-9) continue;  // does not span the interval
    std::vector<std::pair<double, double>> next;
    for (auto [a, b] : solid) {
      if (o.bottom > a) next.push_back({a, std::min(b, o.bottom)});
      if (o.top < b) next.push_back({std::max(a, o.top), b});
    }
    solid.clear();
    for (auto& s : next) {
      if (s.second - s.first > 1e-9) solid.push_back(s);
    }
  }
  return solid;
}

// Parts of [a, b] not covered by `cover`.
std::vector<std::pair<double, double>> Subtract(
    double a, double b, const std::vector<std::pair<double, double>>& cover) {
  std::vector<std::pair<double, double>> out = {{a, b}};
  for (auto [c0, c1] : cover) {
    std::vector<std::pair<double, double>> next;
    for (auto [s0, s1] : out) {
      if (c1 <= s0 || c0 >= s1) {
        next.push_back({s0, s1});
        continue;
      }
      if (c0 > s0) next.push_back({s0, c0});
      if (c1 < s1) next.push_back({c1, s1});
    }
    out = next;
  }
  return out;
}

void AddWall(const World& w, const Wall& wl, Mesh* m) {
  const Vector2d d = wl.to - wl.from;
  const double len = d.norm(), ht = wl.thickness / 2;
  const int tex = TextureIndex(w, wl.texture);
  std::vector<double> xs = {-ht, len + ht};
  for (const auto& o : wl.openings) {
    xs.push_back(o.start);
    xs.push_back(o.end);
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end(), [](double a, double b) { return b - a < 1e-9; }),
           xs.end());
  const auto T = PlanarFrame(wl.from, std::atan2(d.y(), d.x()), wl.base_z);
  for (size_t i = 0; i + 1 < xs.size(); ++i) {
    const double x0 = xs[i], x1 = xs[i + 1];
    const auto prev = i > 0 ? SolidZ(wl, xs[i - 1], x0) : std::vector<std::pair<double, double>>{};
    const auto next =
        i + 2 < xs.size() ? SolidZ(wl, x1, xs[i + 2]) : std::vector<std::pair<double, double>>{};
    for (auto [z0, z1] : SolidZ(wl, x0, x1)) {
      BoxSpec b{T, x0, x1, -ht, ht, z0, z1};
      b.bottom = z0 > 1e-9;
      b.xmin = b.xmax = false;
      AddBox(m, b, Vector3d::Zero(), tex, -1);
      for (auto [a, c] : Subtract(z0, z1, prev)) {
        BoxSpec e{T, x0, x1, -ht, ht, a, c};
        e.top = e.bottom = e.ymin = e.ymax = e.xmax = false;
        AddBox(m, e, Vector3d::Zero(), tex, -1);
      }
      for (auto [a, c] : Subtract(z0, z1, next)) {
        BoxSpec e{T, x0, x1, -ht, ht, a, c};
        e.top = e.bottom = e.ymin = e.ymax = e.xmin = false;
        AddBox(m, e, Vector3d::Zero(), tex, -1);
      }
    }
  }
}

void AddRamp(const World& w, const Ramp& r, Mesh* m) {
  Vector2d from = r.from, to = r.to;
  double z_lo = r.z_from, z_hi = r.z_to;
  if (z_hi < z_lo) {
    std::swap(from, to);
    std::swap(z_lo, z_hi);
  }
  const Vector2d d = to - from;
  const double len = d.norm(), hw = r.width / 2;
  const int tex = TextureIndex(w, r.texture);
  const auto T = PlanarFrame(from, std::atan2(d.y(), d.x()), 0.0);
  auto P = [&](double x, double y, double z) { return Vector3d(T * Vector3d(x, y, z)); };
  if (r.steps == 0) {
    const Vector3d o = P(0, 0, 0);
    AddQuad(m, P(0, -hw, z_lo), P(len, -hw, z_hi), P(len, hw, z_hi), P(0, hw, z_lo), o, tex, -1);
    const Face right =
        MakeFace(o, T.linear() * -Vector3d::UnitY(), T.linear() * Vector3d::UnitX(), tex, -1);
    const Face left =
        MakeFace(o, T.linear() * Vector3d::UnitY(), T.linear() * -Vector3d::UnitX(), tex, -1);
    AddTri(m, P(0, -hw, z_lo), P(len, -hw, z_lo), P(len, -hw, z_hi), right);
    AddTri(m, P(len, hw, z_lo), P(0, hw, z_lo), P(len, hw, z_hi), left);
    BoxSpec end{T, len, len, -hw, hw, z_lo, z_hi};
    end.top = end.bottom = end.ymin = end.ymax = end.xmin = false;
    AddBox(m, end, Vector3d::Zero(), tex, -1);
    return;
  }
  const double step_len = len / r.steps, rise = (z_hi - z_lo) / r.steps;
  for (int i = 0; i < r.steps; ++i) {
    BoxSpec b{T, i * step_len, (i + 1) * step_len, -hw, hw, z_lo, z_lo + (i + 1) * rise};
    b.bottom = false;
    b.xmin = false;
    b.xmax = (i == r.steps - 1);
    AddBox(m, b, Vector3d::Zero(), tex, -1);
    BoxSpec riser{T, i * step_len, i * step_len, -hw, hw, z_lo + i * rise, z_lo + (i + 1) * rise};
    riser.top = riser.bottom = riser.ymin = riser.ymax = riser.xmax = false;
    AddBox(m, riser, Vector3d::Zero(), tex, -1);
  }
}

void AddCylinder(const Object& o, int tex, int obj, Mesh* m) {
  const int kSides = 24;
  const double r = o.size.x() / 2, z0 = o.position.z(), z1 = o.position.z() + o.size.z();
  const Vector3d c(o.position.x(), o.position.y(), 0);
  auto rim = [&](int i, double z) {
    const double a = 2 * M_PI * i / kSides;
    return Vector3d(c.x() + r * std::cos(a), c.y() + r * std::sin(a), z);
  };
  const Face top = MakeFace(Vector3d::Zero(), Vector3d::UnitZ(), Vector3d::UnitX(), tex, obj);
  for (int i = 0; i < kSides; ++i) {
    AddQuad(m, rim(i, z0), rim(i + 1, z0), rim(i + 1, z1), rim(i, z1), rim(i, z0), tex, obj);
    AddTri(m, Vector3d(c.x(), c.y(), z1), rim(i, z1), rim(i + 1, z1), top);
  }
}

// Points of triangle a b c on the grid of `spacing` in its face's (u, v) frame, each placed
// on the triangle itself. The face frame only fixes the grid: its origin need not lie in the
// triangle's plane (a box's top shares the texture origin at the box's base, a ceiling the
// world origin), so positions come from the barycentric coordinates, never from origin +
// s u + q v. Empty when the triangle is degenerate in that frame.
std::vector<Vector3f> SampleTriangle(const Vector3f& a, const Vector3f& b, const Vector3f& c,
                                     const Face& f, double spacing) {
  auto uv = [&](const Vector3f& p) {
    return Vector2d((p - f.origin).dot(f.u), (p - f.origin).dot(f.v));
  };
  const Vector2d A = uv(a), B = uv(b), C = uv(c);
  const double det = (B - A).x() * (C - A).y() - (B - A).y() * (C - A).x();
  if (std::abs(det) < 1e-12) return {};
  std::vector<Vector3f> out;
  const Vector2d lo = A.cwiseMin(B).cwiseMin(C), hi = A.cwiseMax(B).cwiseMax(C);
  for (double s = std::ceil(lo.x() / spacing) * spacing; s <= hi.x(); s += spacing) {
    for (double q = std::ceil(lo.y() / spacing) * spacing; q <= hi.y(); q += spacing) {
      const Vector2d P(s, q);
      const double l1 = ((P - A).x() * (C - A).y() - (P - A).y() * (C - A).x()) / det;
      const double l2 = ((B - A).x() * (P - A).y() - (B - A).y() * (P - A).x()) / det;
      if (l1 < -1e-9 || l2 < -1e-9 || l1 + l2 > 1 + 1e-9) continue;
      out.push_back(a + static_cast<float>(l1) * (b - a) + static_cast<float>(l2) * (c - a));
    }
  }
  return out;
}

// Gives the faces from `first` on the keys of object `o`: its name and each face's plane in
// the object's frame T, so that a moved object keeps its look.
void SetObjectKeys(const Object& o, const Eigen::Isometry3d& T, size_t first, Mesh* m) {
  uint64_t salt = 0x0B1Eull;
  for (const char ch : o.name) salt = MixKey(salt, static_cast<unsigned char>(ch));
  const Eigen::Isometry3d T_inv = T.inverse();
  for (size_t t = first; t < m->faces.size(); ++t) {
    Face& f = m->faces[t];
    const Vector3d a = T_inv * m->vertices[m->triangles[t][0]].cast<double>();
    const Vector3d n = T_inv.linear() * f.normal.cast<double>();
    f.surface_key = PlaneKey(salt, n, n.dot(a));
  }
}

// Appends the triangles of one object of any kind.
void AppendObjectTriangles(const World& world, const Object& o, int object_index,
                           const Eigen::Isometry3d& T, Mesh* m) {
  const int tex = TextureIndex(world, o.texture);
  if (o.kind == "cylinder") {
    AddCylinder(o, tex, object_index, m);
    return;
  }
  const double hx = o.size.x() / 2, hy = o.size.y() / 2, h = o.size.z();
  const Vector3d tex_origin(-hx, -hy, 0);
  if (o.kind == "box") {
    BoxSpec b{T, -hx, hx, -hy, hy, 0, h};
    b.bottom = o.position.z() > 1e-6;
    AddBox(m, b, tex_origin, tex, object_index);
    return;
  }
  // table: a top slab on four legs
  AddBox(m, BoxSpec{T, -hx, hx, -hy, hy, h - o.top_thickness, h}, tex_origin, tex, object_index);
  const double lx = hx - o.leg_inset, ly = hy - o.leg_inset, ls = o.leg_size / 2;
  for (int sx : {-1, 1}) {
    for (int sy : {-1, 1}) {
      const double cx = sx * (lx - ls), cy = sy * (ly - ls);
      BoxSpec leg{T, cx - ls, cx + ls, cy - ls, cy + ls, 0, h - o.top_thickness};
      leg.top = false;
      leg.bottom = o.position.z() > 1e-6;
      AddBox(m, leg, tex_origin, tex, object_index);
    }
  }
}

}  // namespace

void AppendObjectMesh(const World& world, const Object& o, int object_index, Mesh* m) {
  const auto T = PlanarFrame(o.position.head<2>(), o.yaw, o.position.z());
  const size_t first = m->faces.size();
  AppendObjectTriangles(world, o, object_index, T, m);
  SetObjectKeys(o, T, first, m);
}

Mesh BuildMesh(const World& world) {
  Mesh m;
  for (const auto& r : world.rooms) AddRoom(world, r, &m);
  for (const auto& wl : world.walls) AddWall(world, wl, &m);
  for (size_t i = 0; i < world.objects.size(); ++i) {
    AppendObjectMesh(world, world.objects[i], static_cast<int>(i), &m);
  }
  for (const auto& r : world.ramps) AddRamp(world, r, &m);
  return m;
}

std::vector<Vector3f> SampleSurfaces(const Mesh& mesh, double spacing,
                                     const Eigen::AlignedBox3f& bounds) {
  std::vector<Vector3f> out;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vector3f a = mesh.vertices[tri[0]], b = mesh.vertices[tri[1]], c = mesh.vertices[tri[2]];
    Eigen::AlignedBox3f tb(a);
    tb.extend(b);
    tb.extend(c);
    if (!bounds.intersects(tb)) continue;
    for (const Vector3f& p : SampleTriangle(a, b, c, mesh.faces[t], spacing)) {
      if (bounds.contains(p)) out.push_back(p);
    }
  }
  return out;
}

double GroundHeight(const World& world, const Eigen::Vector2d& xy) {
  for (const auto& r : world.ramps) {
    const Vector2d d = r.to - r.from;
    const double len = d.norm();
    const double s = (xy - r.from).dot(d) / len;
    const double lat = std::abs((xy - r.from).x() * d.y() - (xy - r.from).y() * d.x()) / len;
    if (s < 0 || s > len || lat > r.width / 2) continue;
    double f = s / len;
    if (r.steps > 0) {
      const bool up = r.z_to >= r.z_from;
      const double k = up ? std::floor(f * r.steps) + 1 : std::ceil(f * r.steps);
      f = std::min(k / r.steps, 1.0);
      if (!up) f = std::max(f, 0.0);
    }
    return r.z_from + f * (r.z_to - r.z_from);
  }
  for (const auto& r : world.rooms) {
    if (!r.has_floor) continue;
    World one;
    one.rooms.push_back(r);
    if (RoomAt(one, xy) != nullptr) return r.floor_z;
  }
  return 0.0;
}

}  // namespace exomap::sim
