#pragma once
// Occupancy-map importer: a grey image (a ROS map's PGM, P5 binary or P2 ascii, or a PNG;
// read with OpenCV) with a resolution and an origin becomes a World. Occupied cells are extruded to walls from floor to ceiling
// (runs of cells are merged into rectangles to keep the wall count small), one floor and
// ceiling cover the map, and place labels come from a side file (place_labels.h).

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "sim/world.h"

namespace exomap::sim {

// An 8- or 16-bit grey image, row 0 at the top as stored in the file. A PGM whose maxval is
// not 255 or 65535 is scaled to the full range when read.
struct OccupancyImage {
  int width = 0;
  int height = 0;
  int max_value = 255;           // 255 (8 bit) or 65535 (16 bit)
  std::vector<uint16_t> pixels;  // row-major, width * height
};

// Decodes the bytes of a grey image file (PGM P5 or P2, PNG, ...); an unreadable, truncated
// or colour image is kInvalidArgument naming `source_name`.
core::StatusOr<OccupancyImage> DecodeOccupancyImage(const std::string& bytes,
                                                    const std::string& source_name);

// Reads a grey image file; a missing file is kNotFound, others as DecodeOccupancyImage.
core::StatusOr<OccupancyImage> ReadOccupancyImage(const std::filesystem::path& path);

// How to interpret the map, as ROS map_server does (occupancy p = (max - v) / max).
struct OccupancyImportOptions {
  double resolution = 0.05;                         // metres per cell
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // world (x, y) of the lower-left corner
  double occupied_threshold = 0.65;                  // p > this is a wall cell
  bool negate = false;                               // true: white means occupied
  double floor_z = 0.0;
  double ceiling_z = 2.5;  // wall top and ceiling height
  int min_component_cells = 1;  // drop 8-connected occupied specks smaller than this
  std::string name = "imported";
  std::filesystem::path labels;  // optional place-labels YAML; empty = none

  // Returns false and says why when an option is out of range.
  bool IsValid(std::string* why) const;
};

// The imported world and what the import did.
struct OccupancyImportResult {
  World world;
  int width = 0, height = 0;     // cells
  int64_t occupied_cells = 0;    // after speck removal
  int64_t dropped_cells = 0;     // occupied cells removed as specks
  int rectangles = 0;            // walls produced by the run-length merge
};

// Converts an already-read image (useful for tests and for maps from other sources).
core::StatusOr<OccupancyImportResult> ImportOccupancyImage(const OccupancyImage& image,
                                                           const OccupancyImportOptions& options);

// Reads `image_path` (and options.labels when set) and imports it.
core::StatusOr<OccupancyImportResult> ImportOccupancyMap(const std::filesystem::path& image_path,
                                                         const OccupancyImportOptions& options);

}  // namespace exomap::sim
