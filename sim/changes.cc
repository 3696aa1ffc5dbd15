#include "sim/changes.h"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "core/eval/point_index.h"
#include "sim/mesh.h"

namespace exomap::sim {
namespace {

bool SameObject(const Object& a, const Object& b) {
  return a.kind == b.kind && a.position.isApprox(b.position, 1e-9) &&
         std::abs(a.yaw - b.yaw) < 1e-9 && a.size.isApprox(b.size, 1e-9) &&
         a.top_thickness == b.top_thickness && a.leg_size == b.leg_size &&
         a.leg_inset == b.leg_inset;
}

const Object* FindObject(const World& w, const std::string& name) {
  for (const auto& o : w.objects) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

// Adds the samples of object `o` of world `w` that no surface of `other` (the other world's
// mesh) covers (within one spacing): where a moved object overlaps its old place, or an
// added one stands against a wall, nothing changed that a sensor could see.
void AddSamples(const World& w, const Object& o, const Mesh& other, int32_t label,
                double spacing, const Eigen::AlignedBox3f& bounds, ChangeCloud* out) {
  Mesh m;
  AppendObjectMesh(w, o, 0, &m);
  const auto samples = SampleSurfaces(m, spacing, bounds);
  if (samples.empty()) return;
  Eigen::AlignedBox3f near;
  for (const auto& p : samples) near.extend(p);
  const Eigen::Vector3f pad = Eigen::Vector3f::Constant(static_cast<float>(2 * spacing));
  near = Eigen::AlignedBox3f(near.min() - pad, near.max() + pad);
  const core::PointIndex covered(SampleSurfaces(other, spacing, near));
  for (const auto& p : samples) {
    if (covered.AnyWithin(p, spacing)) continue;
    out->points.push_back(p);
    out->labels.push_back(label);
  }
}

}  // namespace

core::StatusOr<std::vector<Change>> LoadChangesYaml(const std::filesystem::path& path) {
  std::vector<Change> out;
  try {
    const YAML::Node root = YAML::LoadFile(path.string());
    int i = 0;
    for (const auto& n : root["changes"]) {
      Change c;
      c.op = n["op"] ? n["op"].as<std::string>() : "";
      const std::string where = path.string() + ": change " + std::to_string(i++);
      if (c.op == "add") {
        if (!n["object"]) return core::InvalidArgument(where + ": 'add' needs an object");
        auto o = ParseObjectYaml(YAML::Dump(n["object"]), where);
        if (!o.ok()) return o.status();
        c.object = *o;
        c.name = c.object.name;
      } else if (c.op == "remove" || c.op == "move") {
        if (!n["name"]) return core::InvalidArgument(where + ": '" + c.op + "' needs a name");
        c.name = n["name"].as<std::string>();
        if (n["position"]) {
          const auto p = n["position"];
          c.position = Eigen::Vector3d(p[0].as<double>(), p[1].as<double>(), p[2].as<double>());
        }
        if (n["yaw_deg"]) c.yaw = n["yaw_deg"].as<double>() * M_PI / 180.0;
      } else {
        return core::InvalidArgument(where + ": op must be add, remove or move, not '" + c.op +
                                     "'");
      }
      out.push_back(c);
    }
  } catch (const YAML::Exception& e) {
    return core::InvalidArgument(path.string() + ": " + e.what());
  }
  return out;
}

core::StatusOr<World> ApplyChanges(const World& world, const std::vector<Change>& changes) {
  World w = world;
  for (const auto& c : changes) {
    auto it = std::find_if(w.objects.begin(), w.objects.end(),
                           [&](const Object& o) { return o.name == c.name; });
    if (c.op == "add") {
      if (it != w.objects.end()) {
        return core::InvalidArgument("change adds object '" + c.name + "', which exists");
      }
      w.objects.push_back(c.object);
      continue;
    }
    if (it == w.objects.end()) {
      return core::InvalidArgument("change " + c.op + "s unknown object '" + c.name + "'");
    }
    if (c.op == "remove") {
      w.objects.erase(it);
    } else {
      if (c.position) it->position = *c.position;
      if (c.yaw) it->yaw = *c.yaw;
    }
  }
  EXOMAP_RETURN_IF_ERROR(ValidateWorld(w));
  return w;
}

ChangeCloud ChangedSurfaces(const World& before, const World& after, double spacing,
                            const Eigen::AlignedBox3f& bounds) {
  ChangeCloud out;
  const Mesh before_mesh = BuildMesh(before), after_mesh = BuildMesh(after);
  for (const auto& o : after.objects) {
    const Object* old = FindObject(before, o.name);
    if (old == nullptr || !SameObject(*old, o)) {
      AddSamples(after, o, before_mesh, kChangeAdded, spacing, bounds, &out);
    }
  }
  for (const auto& o : before.objects) {
    const Object* now = FindObject(after, o.name);
    if (now == nullptr || !SameObject(*now, o)) {
      AddSamples(before, o, after_mesh, kChangeRemoved, spacing, bounds, &out);
    }
  }
  return out;
}

}  // namespace exomap::sim
