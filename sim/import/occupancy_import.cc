#include "sim/import/occupancy_import.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "sim/import/place_labels.h"

namespace exomap::sim {
namespace {

using core::InvalidArgument;
using core::StatusOr;

constexpr double kMinWallLength = 1e-3;  // metres; ValidateWorld rejects zero-length walls

// Reads the next header integer after skipping whitespace and '#' comments.
bool NextHeaderInt(const std::string& b, size_t* pos, long* value) {
  while (*pos < b.size()) {
    if (b[*pos] == '#') {
      while (*pos < b.size() && b[*pos] != '\n') ++*pos;
    } else if (std::isspace(static_cast<unsigned char>(b[*pos]))) {
      ++*pos;
    } else {
      break;
    }
  }
  if (*pos >= b.size() || !std::isdigit(static_cast<unsigned char>(b[*pos]))) return false;
  long v = 0;
  while (*pos < b.size() && std::isdigit(static_cast<unsigned char>(b[*pos]))) {
    v = v * 10 + (b[*pos] - '0');
    if (v > 100000000) return false;
    ++*pos;
  }
  *value = v;
  return true;
}

// A rectangle of cells: columns [c0, c1), rows [r0, r1).
struct CellRect {
  int c0, c1, r0, r1;
};

// Row-wise runs, then runs with identical column spans in consecutive rows are merged.
std::vector<CellRect> MergeRectangles(const std::vector<uint8_t>& occ, int w, int h) {
  std::vector<CellRect> done;
  std::map<std::pair<int, int>, int> open;  // (c0, c1) -> r0 of the rectangle still growing
  for (int r = 0; r <= h; ++r) {
    std::map<std::pair<int, int>, int> next;
    if (r < h) {
      for (int c = 0; c < w;) {
        if (!occ[static_cast<size_t>(r) * w + c]) {
          ++c;
          continue;
        }
        int e = c;
        while (e < w && occ[static_cast<size_t>(r) * w + e]) ++e;
        auto it = open.find({c, e});
        next[{c, e}] = it != open.end() ? it->second : r;
        if (it != open.end()) open.erase(it);
        c = e;
      }
    }
    for (const auto& [span, r0] : open) done.push_back({span.first, span.second, r0, r});
    open = std::move(next);
  }
  return done;
}

// Merges rows first and columns first (on the transposed grid) and keeps the smaller set.
std::vector<CellRect> FewestRectangles(const std::vector<uint8_t>& occ, int w, int h) {
  std::vector<CellRect> rows = MergeRectangles(occ, w, h);
  std::vector<uint8_t> t(occ.size());
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) t[static_cast<size_t>(c) * h + r] = occ[static_cast<size_t>(r) * w + c];
  }
  std::vector<CellRect> cols = MergeRectangles(t, h, w);
  if (cols.size() >= rows.size()) return rows;
  for (CellRect& rc : cols) rc = {rc.r0, rc.r1, rc.c0, rc.c1};  // transpose back
  return cols;
}

// Clears 8-connected components smaller than `min_cells`; returns the cells cleared.
int64_t DropSpecks(std::vector<uint8_t>* occ, int w, int h, int min_cells) {
  if (min_cells <= 1) return 0;
  std::vector<uint8_t> seen(occ->size(), 0);
  std::vector<int> stack, comp;
  int64_t dropped = 0;
  for (int start = 0; start < w * h; ++start) {
    if (!(*occ)[start] || seen[start]) continue;
    comp.clear();
    stack.assign(1, start);
    seen[start] = 1;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      comp.push_back(i);
      const int r = i / w, c = i % w;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int rr = r + dr, cc = c + dc;
          if (rr < 0 || rr >= h || cc < 0 || cc >= w) continue;
          const int j = rr * w + cc;
          if ((*occ)[j] && !seen[j]) {
            seen[j] = 1;
            stack.push_back(j);
          }
        }
      }
    }
    if (static_cast<int>(comp.size()) < min_cells) {
      for (int i : comp) (*occ)[i] = 0;
      dropped += static_cast<int64_t>(comp.size());
    }
  }
  return dropped;
}

// A wall slab covering the cell rectangle, along its longer side.
Wall WallFromRect(const CellRect& rc, int h, const OccupancyImportOptions& o) {
  const double x0 = o.origin.x() + rc.c0 * o.resolution, x1 = o.origin.x() + rc.c1 * o.resolution;
  const double y0 = o.origin.y() + (h - rc.r1) * o.resolution;
  const double y1 = o.origin.y() + (h - rc.r0) * o.resolution;
  // Walls extend thickness/2 past both ends (mesh.h), so the segment is shortened by it;
  // a square keeps a 1 mm segment.
  Wall wall;
  if (x1 - x0 >= y1 - y0) {
    const double t = y1 - y0, inset = std::min(0.5 * t, 0.5 * (x1 - x0 - kMinWallLength));
    wall.from = {x0 + inset, 0.5 * (y0 + y1)};
    wall.to = {x1 - inset, 0.5 * (y0 + y1)};
    wall.thickness = t;
  } else {
    const double t = x1 - x0, inset = std::min(0.5 * t, 0.5 * (y1 - y0 - kMinWallLength));
    wall.from = {0.5 * (x0 + x1), y0 + inset};
    wall.to = {0.5 * (x0 + x1), y1 - inset};
    wall.thickness = t;
  }
  wall.base_z = o.floor_z;
  wall.height = o.ceiling_z - o.floor_z;
  return wall;
}

// Default textures of an imported world: textured walls, a plain-ish floor and ceiling.
void AddDefaultTextures(World* world) {
  Texture wall{"imported_wall", "noise", {190, 185, 170}, 11, 1.0, ""};
  Texture floor{"imported_floor", "checker", {120, 110, 100}, 12, 0.6, ""};
  Texture ceiling{"imported_ceiling", "noise", {230, 230, 230}, 13, 2.0, ""};
  world->textures = {wall, floor, ceiling};
  world->default_texture = "imported_wall";
}

}  // namespace

bool OccupancyImportOptions::IsValid(std::string* why) const {
  if (!(resolution > 0)) return *why = "resolution must be > 0 metres per cell", false;
  if (!(occupied_threshold > 0 && occupied_threshold < 1)) {
    return *why = "occupied_threshold must lie in (0, 1)", false;
  }
  if (!(ceiling_z > floor_z)) return *why = "ceiling_z must exceed floor_z", false;
  return true;
}

StatusOr<PgmImage> ParsePgm(const std::string& b, const std::string& source_name) {
  if (b.size() < 2 || b[0] != 'P' || (b[1] != '5' && b[1] != '2')) {
    return InvalidArgument(source_name + ": not a PGM image (expected magic 'P5' or 'P2')");
  }
  const bool binary = b[1] == '5';
  size_t pos = 2;
  long w = 0, h = 0, maxv = 0;
  if (!NextHeaderInt(b, &pos, &w) || !NextHeaderInt(b, &pos, &h) ||
      !NextHeaderInt(b, &pos, &maxv) || w <= 0 || h <= 0 || maxv <= 0 || maxv > 65535 ||
      w * h > 200000000) {
    return InvalidArgument(source_name + ": bad PGM header (width, height, maxval)");
  }
  PgmImage img{static_cast<int>(w), static_cast<int>(h), static_cast<int>(maxv), {}};
  const size_t n = static_cast<size_t>(w) * h;
  img.pixels.resize(n);
  if (binary) {
    ++pos;  // the single whitespace after maxval
    const size_t bpp = maxv > 255 ? 2 : 1;
    if (b.size() < pos + n * bpp) {
      return InvalidArgument(source_name + ": truncated PGM data (" +
                             std::to_string(b.size() - std::min(pos, b.size())) + " bytes, need " +
                             std::to_string(n * bpp) + ")");
    }
    for (size_t i = 0; i < n; ++i) {
      const auto* p = reinterpret_cast<const unsigned char*>(b.data() + pos + i * bpp);
      img.pixels[i] = bpp == 2 ? static_cast<uint16_t>(p[0] << 8 | p[1]) : p[0];
    }
  } else {
    for (size_t i = 0; i < n; ++i) {
      long v = 0;
      if (!NextHeaderInt(b, &pos, &v) || v > maxv) {
        return InvalidArgument(source_name + ": bad or missing P2 pixel value at index " +
                               std::to_string(i));
      }
      img.pixels[i] = static_cast<uint16_t>(v);
    }
  }
  return img;
}

StatusOr<PgmImage> ReadPgm(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::NotFound("cannot open occupancy map " + path.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ParsePgm(ss.str(), path.string());
}

StatusOr<OccupancyImportResult> ImportOccupancyImage(const PgmImage& image,
                                                     const OccupancyImportOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) return InvalidArgument("occupancy import options: " + why);
  const int w = image.width, h = image.height;
  if (w <= 0 || h <= 0 || image.pixels.size() != static_cast<size_t>(w) * h) {
    return InvalidArgument("occupancy image is empty or its size does not match its pixels");
  }
  std::vector<uint8_t> occ(image.pixels.size());
  for (size_t i = 0; i < occ.size(); ++i) {
    double p = static_cast<double>(image.max_value - image.pixels[i]) / image.max_value;
    if (o.negate) p = 1.0 - p;
    occ[i] = p > o.occupied_threshold;
  }
  OccupancyImportResult res;
  res.width = w;
  res.height = h;
  res.dropped_cells = DropSpecks(&occ, w, h, o.min_component_cells);
  for (uint8_t v : occ) res.occupied_cells += v;
  World& world = res.world;
  world.name = o.name;
  AddDefaultTextures(&world);
  for (const CellRect& rc : FewestRectangles(occ, w, h)) {
    world.walls.push_back(WallFromRect(rc, h, o));
  }
  res.rectangles = static_cast<int>(world.walls.size());
  if (!o.labels.empty()) {
    StatusOr<std::vector<LabelledRect>> rects = ReadPlaceLabels(o.labels);
    if (!rects.ok()) return rects.status();
    world.rooms = RoomsFromLabels(*rects, o.floor_z, o.ceiling_z);
  }
  Room floor;  // last, so labelled rooms win in RoomAt
  floor.name = "building_floor";
  const double x0 = o.origin.x(), y0 = o.origin.y();
  const double x1 = x0 + w * o.resolution, y1 = y0 + h * o.resolution;
  floor.floor = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  floor.floor_z = o.floor_z;
  floor.ceiling_z = o.ceiling_z;
  floor.floor_texture = "imported_floor";
  floor.ceiling_texture = "imported_ceiling";
  world.rooms.push_back(floor);
  return res;
}

StatusOr<OccupancyImportResult> ImportOccupancyMap(const std::filesystem::path& pgm_path,
                                                   const OccupancyImportOptions& options) {
  StatusOr<PgmImage> img = ReadPgm(pgm_path);
  if (!img.ok()) return img.status();
  return ImportOccupancyImage(*img, options);
}

}  // namespace exomap::sim
