#include "sim/import/occupancy_import.h"

#include <algorithm>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "sim/import/place_labels.h"

namespace exomap::sim {
namespace {

using core::InvalidArgument;
using core::StatusOr;

constexpr double kMinWallLength = 1e-3;  // metres; ValidateWorld rejects zero-length walls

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

// Clears 8-connected components smaller than `min_cells` (OpenCV's connected components);
// returns the cells cleared.
int64_t DropSpecks(std::vector<uint8_t>* occ, int w, int h, int min_cells) {
  if (min_cells <= 1) return 0;
  const cv::Mat mask(h, w, CV_8UC1, occ->data());
  cv::Mat labels, stats, centroids;
  cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int64_t dropped = 0;
  for (int i = 0; i < w * h; ++i) {
    const int label = labels.at<int32_t>(i / w, i % w);
    if ((*occ)[i] && stats.at<int32_t>(label, cv::CC_STAT_AREA) < min_cells) {
      (*occ)[i] = 0;
      ++dropped;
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

// The grey levels of a decoded image; an empty (unreadable) or colour image is an error
// naming `source_name`.
StatusOr<OccupancyImage> FromMat(const cv::Mat& image, const std::string& source_name) {
  if (image.empty()) {
    return InvalidArgument(source_name +
                           ": not a readable grey image (a PGM, P5 or P2, or a PNG), or truncated");
  }
  if (image.channels() != 1) {
    return InvalidArgument(source_name + ": has " + std::to_string(image.channels()) +
                           " channels; an occupancy map is a grey image");
  }
  if (image.depth() != CV_8U && image.depth() != CV_16U) {
    return InvalidArgument(source_name + ": grey levels must be 8 or 16 bit");
  }
  OccupancyImage out{image.cols, image.rows, image.depth() == CV_8U ? 255 : 65535, {}};
  cv::Mat wide;
  image.convertTo(wide, CV_16U);
  out.pixels.reserve(static_cast<size_t>(image.cols) * image.rows);
  for (int r = 0; r < wide.rows; ++r) {
    const uint16_t* row = wide.ptr<uint16_t>(r);
    out.pixels.insert(out.pixels.end(), row, row + wide.cols);
  }
  return out;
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

StatusOr<OccupancyImage> DecodeOccupancyImage(const std::string& bytes,
                                              const std::string& source_name) {
  const std::vector<uchar> buffer(bytes.begin(), bytes.end());
  cv::Mat image;
  try {
    if (!buffer.empty()) image = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image.release();
  }
  return FromMat(image, source_name);
}

StatusOr<OccupancyImage> ReadOccupancyImage(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return core::NotFound("cannot open occupancy map " + path.string());
  }
  cv::Mat image;
  try {
    image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image.release();
  }
  return FromMat(image, path.string());
}

StatusOr<OccupancyImportResult> ImportOccupancyImage(const OccupancyImage& image,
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

StatusOr<OccupancyImportResult> ImportOccupancyMap(const std::filesystem::path& image_path,
                                                   const OccupancyImportOptions& options) {
  StatusOr<OccupancyImage> img = ReadOccupancyImage(image_path);
  if (!img.ok()) return img.status();
  return ImportOccupancyImage(*img, options);
}

}  // namespace exomap::sim
