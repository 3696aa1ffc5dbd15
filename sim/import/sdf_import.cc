#include "sim/import/sdf_import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "sim/import/mini_xml.h"
#include "sim/import/place_labels.h"

namespace exomap::sim {
namespace {

using core::InvalidArgument;
using core::Status;
using core::StatusOr;
namespace fs = std::filesystem;

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

// Parses exactly `n` numbers; false otherwise.
bool Numbers(const std::string& text, int n, double* out) {
  std::istringstream ss(text);
  for (int i = 0; i < n; ++i) {
    if (!(ss >> out[i]) || !std::isfinite(out[i])) return false;
  }
  std::string rest;
  return !(ss >> rest);
}

// Walks the SDF element tree, composing poses and collecting boxes.
class SdfReader {
 public:
  SdfReader(const SdfImportOptions& o, std::vector<std::string>* skipped)
      : o_(o), skipped_(skipped) {}

  Status File(const fs::path& path, const Eigen::Isometry3d& parent, const std::string& prefix,
              const XmlElement* include) {
    if (++depth_ > 16) return InvalidArgument(path.string() + ": includes nested too deeply");
    std::ifstream in(path);
    if (!in) return core::NotFound("cannot open SDF file " + path.string());
    std::stringstream ss;
    ss << in.rdbuf();
    auto root = ParseXml(ss.str(), path.string());
    if (!root.ok()) return root.status();
    const XmlElement& sdf = **root;
    if (sdf.name != "sdf") {
      return InvalidArgument(path.string() + ": root element is <" + sdf.name + ">, not <sdf>");
    }
    const std::string src = path.string();
    for (const XmlElement* w : sdf.Children("world")) {
      if (name_.empty()) name_ = w->Attribute("name");
      EXOMAP_RETURN_IF_ERROR(Container(*w, parent, prefix, false, src, fs::path(path).parent_path()));
    }
    for (const XmlElement* m : sdf.Children("model")) {
      EXOMAP_RETURN_IF_ERROR(Model(*m, parent, prefix, src, path.parent_path(), include));
    }
    --depth_;
    return Status::Ok();
  }

  std::vector<SdfBox> boxes;
  std::string name_;

 private:
  StatusOr<Eigen::Isometry3d> PoseOf(const XmlElement& el, const std::string& src) {
    const XmlElement* p = el.Child("pose");
    if (!p) return Eigen::Isometry3d::Identity();
    const std::string rel = p->Attribute("relative_to", p->Attribute("frame"));
    if (!rel.empty()) {
      skipped_->push_back(src + ":" + std::to_string(p->line) + ": pose relative to '" + rel +
                          "' read as relative to its parent");
    }
    std::string text = Trim(p->text);
    auto pose = ParseSdfPose(text);
    if (!pose.ok()) {
      return InvalidArgument(src + ":" + std::to_string(p->line) + ": " + pose.status().message());
    }
    if (p->Attribute("degrees") == "true") {
      double v[6];
      Numbers(text, 6, v);
      std::ostringstream rad;
      rad.precision(17);
      rad << v[0] << ' ' << v[1] << ' ' << v[2] << ' ' << v[3] * M_PI / 180 << ' '
          << v[4] * M_PI / 180 << ' ' << v[5] * M_PI / 180;
      return ParseSdfPose(rad.str());
    }
    return pose;
  }

  bool IsWallName(const std::string& name) const {
    return !o_.wall_name_pattern.empty() &&
           Lower(name).find(Lower(o_.wall_name_pattern)) != std::string::npos;
  }

  // Models, links and includes inside a world or model whose frame is `frame`.
  Status Container(const XmlElement& el, const Eigen::Isometry3d& frame, const std::string& prefix,
                   bool wall, const std::string& src, const fs::path& dir) {
    for (const auto& c : el.children) {
      if (c->name == "model") {
        EXOMAP_RETURN_IF_ERROR(Model(*c, frame, prefix, src, dir, nullptr));
      } else if (c->name == "include") {
        EXOMAP_RETURN_IF_ERROR(Include(*c, frame, prefix, src));
      } else if (c->name == "link") {
        EXOMAP_RETURN_IF_ERROR(Link(*c, frame, prefix, wall, src));
      }
    }
    return Status::Ok();
  }

  // A model; when it comes from an <include>, the include's pose and name replace its own.
  Status Model(const XmlElement& el, const Eigen::Isometry3d& parent, const std::string& prefix,
               const std::string& src, const fs::path& dir, const XmlElement* include) {
    std::string name = el.Attribute("name");
    auto own = PoseOf(el, src);
    if (!own.ok()) return own.status();
    Eigen::Isometry3d pose = parent * *own;
    if (include) {
      if (const XmlElement* n = include->Child("name")) name = Trim(n->text);
      if (include->Child("pose")) pose = parent;  // parent already holds the include's pose
    }
    const std::string full = prefix.empty() ? name : prefix + "/" + name;
    return Container(el, pose, full, IsWallName(name), src, dir);
  }

  Status Include(const XmlElement& el, const Eigen::Isometry3d& parent, const std::string& prefix,
                 const std::string& src) {
    const XmlElement* uri = el.Child("uri");
    const std::string where = src + ":" + std::to_string(el.line);
    if (!uri) return InvalidArgument(where + ": <include> without <uri>");
    const std::string u = Trim(uri->text);
    if (u.rfind("model://", 0) != 0) {
      skipped_->push_back(where + ": include '" + u + "' (only model:// URIs are read offline)");
      return Status::Ok();
    }
    const std::string model = u.substr(8, u.find('/', 8) == std::string::npos
                                              ? std::string::npos
                                              : u.find('/', 8) - 8);
    auto file = Resolve(model);
    if (!file.ok()) return InvalidArgument(where + ": " + file.status().message());
    auto pose = PoseOf(el, src);
    if (!pose.ok()) return pose.status();
    return File(*file, parent * *pose, prefix, &el);
  }

  StatusOr<fs::path> Resolve(const std::string& model) const {
    std::string tried;
    for (const fs::path& dir : o_.model_paths) {
      const fs::path candidate = dir / model / "model.sdf";
      if (fs::exists(candidate)) return candidate;
      tried += " " + candidate.string();
    }
    return core::NotFound("model://" + model + " not found; tried" + tried);
  }

  Status Link(const XmlElement& el, const Eigen::Isometry3d& model, const std::string& prefix,
              bool model_is_wall, const std::string& src) {
    auto own = PoseOf(el, src);
    if (!own.ok()) return own.status();
    const Eigen::Isometry3d link = model * *own;
    const std::string lname = el.Attribute("name");
    const bool wall = model_is_wall || IsWallName(lname);
    std::vector<const XmlElement*> shapes = el.Children("collision");
    if (o_.use_visuals) {
      for (const XmlElement* v : el.Children("visual")) shapes.push_back(v);
    }
    for (const XmlElement* c : shapes) {
      const std::string name = prefix + "/" + lname + "/" + c->Attribute("name");
      auto cp = PoseOf(*c, src);
      if (!cp.ok()) return cp.status();
      EXOMAP_RETURN_IF_ERROR(Geometry(*c, link * *cp, name, wall, src));
    }
    return Status::Ok();
  }

  Status Geometry(const XmlElement& shape, const Eigen::Isometry3d& pose, const std::string& name,
                  bool wall, const std::string& src) {
    const XmlElement* g = shape.Child("geometry");
    const std::string where = src + ":" + std::to_string(shape.line) + ": " + name;
    if (!g || g->children.empty()) return InvalidArgument(where + ": no <geometry>");
    const XmlElement& kind = *g->children.front();
    SdfBox box{name, wall, pose, Eigen::Vector3d::Zero(), false};
    double v[3];
    if (kind.name == "box") {
      const XmlElement* s = kind.Child("size");
      if (!s || !Numbers(s->text, 3, v) || v[0] <= 0 || v[1] <= 0 || v[2] <= 0) {
        return InvalidArgument(where + ": <box><size> needs three positive numbers");
      }
      box.size = {v[0], v[1], v[2]};
    } else if (kind.name == "cylinder") {
      const XmlElement* r = kind.Child("radius");
      const XmlElement* l = kind.Child("length");
      if (!r || !l || !Numbers(r->text, 1, &v[0]) || !Numbers(l->text, 1, &v[1]) || v[0] <= 0 ||
          v[1] <= 0) {
        return InvalidArgument(where + ": <cylinder> needs positive <radius> and <length>");
      }
      box.size = {2 * v[0], 2 * v[0], v[1]};
      box.cylinder = true;
    } else {
      skipped_->push_back(name + ": " + kind.name + " geometry is not imported");
      return Status::Ok();
    }
    boxes.push_back(box);
    return Status::Ok();
  }

  const SdfImportOptions& o_;
  std::vector<std::string>* skipped_;
  int depth_ = 0;
};

// Yaw of an upright rotation, or false when it tilts more than `max_tilt` radians.
bool UprightYaw(const Eigen::Matrix3d& r, double max_tilt, double* yaw) {
  const double tilt = std::acos(std::clamp(r(2, 2), -1.0, 1.0));
  *yaw = std::atan2(r(1, 0), r(0, 0));
  return tilt <= max_tilt;
}

// The upright, axis-aligned box around a tilted one: centre and size.
void BoundingBox(const SdfBox& b, Eigen::Vector3d* centre, Eigen::Vector3d* size) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c(i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.5 : -0.5);
    const Eigen::Vector3d p = b.pose * c.cwiseProduct(b.size);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  *centre = 0.5 * (lo + hi);
  *size = hi - lo;
}

Wall WallFromBox(const Eigen::Vector3d& c, const Eigen::Vector3d& size, double yaw) {
  Eigen::Vector2d dir(std::cos(yaw), std::sin(yaw));
  double len = size.x(), thick = size.y();
  if (size.y() > size.x()) {
    dir = Eigen::Vector2d(-dir.y(), dir.x());
    std::swap(len, thick);
  }
  // Walls extend thickness/2 past both ends (mesh.h): shorten the segment by that much.
  const double half = 0.5 * std::max(len - thick, 1e-3);
  Wall w;
  w.from = c.head<2>() - half * dir;
  w.to = c.head<2>() + half * dir;
  w.thickness = thick;
  w.base_z = c.z() - 0.5 * size.z();
  w.height = size.z();
  w.texture = "sdf_wall";
  return w;
}

}  // namespace

StatusOr<Eigen::Isometry3d> ParseSdfPose(const std::string& text) {
  double v[6];
  if (!Numbers(text, 6, v)) {
    return InvalidArgument("pose '" + text + "' must be six numbers 'x y z roll pitch yaw'");
  }
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  t.linear() = (Eigen::AngleAxisd(v[5], Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(v[4], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(v[3], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

StatusOr<std::vector<SdfBox>> ReadSdfBoxes(const fs::path& path, const SdfImportOptions& options,
                                           std::vector<std::string>* skipped) {
  SdfImportOptions o = options;
  if (o.model_paths.empty()) {
    o.model_paths = {path.parent_path() / ".." / "models", path.parent_path()};
  }
  SdfReader reader(o, skipped);
  EXOMAP_RETURN_IF_ERROR(reader.File(path, Eigen::Isometry3d::Identity(), "", nullptr));
  return reader.boxes;
}

StatusOr<SdfImportResult> ImportSdfWorld(const fs::path& path, const SdfImportOptions& o) {
  if (!(o.ceiling_z > o.floor_z)) return InvalidArgument("SDF import: ceiling_z <= floor_z");
  SdfImportResult res;
  auto boxes = ReadSdfBoxes(path, o, &res.skipped);
  if (!boxes.ok()) return boxes.status();
  if (boxes->empty()) return InvalidArgument(path.string() + ": no boxes or cylinders found");
  World& w = res.world;
  w.name = o.name.empty() ? path.stem().string() : o.name;
  w.textures = {{"sdf_wall", "brick", {170, 90, 70}, 21, 1.0, ""},
                {"sdf_object", "noise", {150, 120, 90}, 22, 0.5, ""},
                {"sdf_floor", "checker", {200, 190, 170}, 23, 0.8, ""},
                {"sdf_ceiling", "noise", {235, 235, 235}, 24, 2.0, ""}};
  w.default_texture = "sdf_object";
  std::map<std::string, int> seen;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const SdfBox& b : *boxes) {
    Eigen::Vector3d c = b.pose.translation(), size = b.size;
    double yaw = 0;
    if (!UprightYaw(b.pose.linear(), o.max_tilt_deg * M_PI / 180, &yaw)) {
      BoundingBox(b, &c, &size);
      yaw = 0;
      ++res.tilted;
    }
    if (b.is_wall && !b.cylinder) {
      w.walls.push_back(WallFromBox(c, size, yaw));
      lo = lo.cwiseMin(w.walls.back().from).cwiseMin(w.walls.back().to);
      hi = hi.cwiseMax(w.walls.back().from).cwiseMax(w.walls.back().to);
      continue;
    }
    Object ob;
    const int n = ++seen[b.name];
    ob.name = n == 1 ? b.name : b.name + "#" + std::to_string(n);
    ob.kind = b.cylinder ? "cylinder" : "box";
    ob.position = Eigen::Vector3d(c.x(), c.y(), c.z() - 0.5 * size.z());
    ob.yaw = yaw;
    ob.size = size;
    ob.texture = "sdf_object";
    w.objects.push_back(ob);
  }
  res.walls = static_cast<int>(w.walls.size());
  res.objects = static_cast<int>(w.objects.size());
  if (!o.labels.empty()) {
    auto rects = ReadPlaceLabels(o.labels);
    if (!rects.ok()) return rects.status();
    w.rooms = RoomsFromLabels(*rects, o.floor_z, o.ceiling_z);
  }
  if (res.walls > 0) {
    Room floor;
    floor.name = "building_floor";
    floor.floor = {{lo.x(), lo.y()}, {hi.x(), lo.y()}, {hi.x(), hi.y()}, {lo.x(), hi.y()}};
    floor.floor_z = o.floor_z;
    floor.ceiling_z = o.ceiling_z;
    floor.floor_texture = "sdf_floor";
    floor.ceiling_texture = "sdf_ceiling";
    w.rooms.push_back(floor);
  }
  return res;
}

}  // namespace exomap::sim
