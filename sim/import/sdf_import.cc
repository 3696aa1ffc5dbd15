#include "sim/import/sdf_import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <tinyxml2.h>

#include "sim/import/place_labels.h"

namespace exomap::sim {
namespace {

using core::InvalidArgument;
using core::Status;
using core::StatusOr;
using tinyxml2::XMLElement;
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

// The element's attribute `key`, or `fallback` when absent.
std::string Attribute(const XMLElement& el, const char* key, const std::string& fallback = "") {
  const char* value = el.Attribute(key);
  return value ? value : fallback;
}

// The text directly inside `el` (up to its first child element), or "" when none.
std::string Text(const XMLElement& el) {
  const char* text = el.GetText();
  return text ? text : "";
}

// The child elements of `el` named `name`, in document order.
std::vector<const XMLElement*> Children(const XMLElement& el, const char* name) {
  std::vector<const XMLElement*> out;
  for (const XMLElement* c = el.FirstChildElement(name); c; c = c->NextSiblingElement(name)) {
    out.push_back(c);
  }
  return out;
}

// Walks the SDF element tree, composing poses and collecting boxes.
class SdfReader {
 public:
  SdfReader(const SdfImportOptions& o, std::vector<std::string>* skipped)
      : o_(o), skipped_(skipped) {}

  Status File(const fs::path& path, const Eigen::Isometry3d& parent, const std::string& prefix,
              const XMLElement* include) {
    if (++depth_ > 16) return InvalidArgument(path.string() + ": includes nested too deeply");
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return core::NotFound("cannot open SDF file " + path.string());
    tinyxml2::XMLDocument doc;
    if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
      return InvalidArgument(path.string() + ":" + std::to_string(doc.ErrorLineNum()) +
                             ": not well-formed XML: " + doc.ErrorStr());
    }
    const XMLElement* root = doc.RootElement();
    if (!root) return InvalidArgument(path.string() + ": no XML element");
    const XMLElement& sdf = *root;
    if (std::string(sdf.Name()) != "sdf") {
      return InvalidArgument(path.string() + ": root element is <" + sdf.Name() + ">, not <sdf>");
    }
    const std::string src = path.string();
    for (const XMLElement* w : Children(sdf, "world")) {
      if (name_.empty()) name_ = Attribute(*w, "name");
      EXOMAP_RETURN_IF_ERROR(Container(*w, parent, prefix, false, src, fs::path(path).parent_path()));
    }
    for (const XMLElement* m : Children(sdf, "model")) {
      EXOMAP_RETURN_IF_ERROR(Model(*m, parent, prefix, src, path.parent_path(), include));
    }
    --depth_;
    return Status::Ok();
  }

  std::vector<SdfBox> boxes;
  std::string name_;

 private:
  // The pose of `el`'s <pose> child (identity without one), in radians.
  StatusOr<Eigen::Isometry3d> PoseOf(const XMLElement& el, const std::string& src) {
    const XMLElement* p = el.FirstChildElement("pose");
    if (!p) return Eigen::Isometry3d::Identity();
    const std::string line = std::to_string(p->GetLineNum());
    const std::string rel = Attribute(*p, "relative_to", Attribute(*p, "frame"));
    if (!rel.empty()) {
      skipped_->push_back(src + ":" + line + ": pose relative to '" + rel +
                          "' read as relative to its parent");
    }
    std::string text = Trim(Text(*p));
    auto pose = ParseSdfPose(text);
    if (!pose.ok()) return InvalidArgument(src + ":" + line + ": " + pose.status().message());
    if (Attribute(*p, "degrees") == "true") {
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
  Status Container(const XMLElement& el, const Eigen::Isometry3d& frame, const std::string& prefix,
                   bool wall, const std::string& src, const fs::path& dir) {
    for (const XMLElement* c = el.FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string name = c->Name();
      if (name == "model") {
        EXOMAP_RETURN_IF_ERROR(Model(*c, frame, prefix, src, dir, nullptr));
      } else if (name == "include") {
        EXOMAP_RETURN_IF_ERROR(Include(*c, frame, prefix, src));
      } else if (name == "link") {
        EXOMAP_RETURN_IF_ERROR(Link(*c, frame, prefix, wall, src));
      }
    }
    return Status::Ok();
  }

  // A model; when it comes from an <include>, the include's pose and name replace its own.
  Status Model(const XMLElement& el, const Eigen::Isometry3d& parent, const std::string& prefix,
               const std::string& src, const fs::path& dir, const XMLElement* include) {
    std::string name = Attribute(el, "name");
    auto own = PoseOf(el, src);
    if (!own.ok()) return own.status();
    Eigen::Isometry3d pose = parent * *own;
    if (include) {
      if (const XMLElement* n = include->FirstChildElement("name")) name = Trim(Text(*n));
      if (include->FirstChildElement("pose")) pose = parent;  // parent already holds the include's pose
    }
    const std::string full = prefix.empty() ? name : prefix + "/" + name;
    return Container(el, pose, full, IsWallName(name), src, dir);
  }

  // An <include> of a model://NAME, read from the model paths; other URIs are skipped.
  Status Include(const XMLElement& el, const Eigen::Isometry3d& parent, const std::string& prefix,
                 const std::string& src) {
    const XMLElement* uri = el.FirstChildElement("uri");
    const std::string where = src + ":" + std::to_string(el.GetLineNum());
    if (!uri) return InvalidArgument(where + ": <include> without <uri>");
    const std::string u = Trim(Text(*uri));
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

  // NAME/model.sdf in the first model path that holds it.
  StatusOr<fs::path> Resolve(const std::string& model) const {
    std::string tried;
    for (const fs::path& dir : o_.model_paths) {
      const fs::path candidate = dir / model / "model.sdf";
      if (fs::exists(candidate)) return candidate;
      tried += " " + candidate.string();
    }
    return core::NotFound("model://" + model + " not found; tried" + tried);
  }

  // The collision (and, with use_visuals, visual) shapes of a <link>.
  Status Link(const XMLElement& el, const Eigen::Isometry3d& model, const std::string& prefix,
              bool model_is_wall, const std::string& src) {
    auto own = PoseOf(el, src);
    if (!own.ok()) return own.status();
    const Eigen::Isometry3d link = model * *own;
    const std::string lname = Attribute(el, "name");
    const bool wall = model_is_wall || IsWallName(lname);
    std::vector<const XMLElement*> shapes = Children(el, "collision");
    if (o_.use_visuals) {
      for (const XMLElement* v : Children(el, "visual")) shapes.push_back(v);
    }
    for (const XMLElement* c : shapes) {
      const std::string name = prefix + "/" + lname + "/" + Attribute(*c, "name");
      auto cp = PoseOf(*c, src);
      if (!cp.ok()) return cp.status();
      EXOMAP_RETURN_IF_ERROR(Geometry(*c, link * *cp, name, wall, src));
    }
    return Status::Ok();
  }

  // A box or cylinder shape becomes a box; other geometry is listed as skipped.
  Status Geometry(const XMLElement& shape, const Eigen::Isometry3d& pose, const std::string& name,
                  bool wall, const std::string& src) {
    const XMLElement* g = shape.FirstChildElement("geometry");
    const std::string where = src + ":" + std::to_string(shape.GetLineNum()) + ": " + name;
    if (!g || !g->FirstChildElement()) return InvalidArgument(where + ": no <geometry>");
    const XMLElement& kind = *g->FirstChildElement();
    const std::string kind_name = kind.Name();
    SdfBox box{name, wall, pose, Eigen::Vector3d::Zero(), false};
    double v[3];
    if (kind_name == "box") {
      const XMLElement* s = kind.FirstChildElement("size");
      if (!s || !Numbers(Text(*s), 3, v) || v[0] <= 0 || v[1] <= 0 || v[2] <= 0) {
        return InvalidArgument(where + ": <box><size> needs three positive numbers");
      }
      box.size = {v[0], v[1], v[2]};
    } else if (kind_name == "cylinder") {
      const XMLElement* r = kind.FirstChildElement("radius");
      const XMLElement* l = kind.FirstChildElement("length");
      if (!r || !l || !Numbers(Text(*r), 1, &v[0]) || !Numbers(Text(*l), 1, &v[1]) || v[0] <= 0 ||
          v[1] <= 0) {
        return InvalidArgument(where + ": <cylinder> needs positive <radius> and <length>");
      }
      box.size = {2 * v[0], 2 * v[0], v[1]};
      box.cylinder = true;
    } else {
      skipped_->push_back(name + ": " + kind_name + " geometry is not imported");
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
