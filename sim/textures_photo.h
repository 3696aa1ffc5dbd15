#pragma once
// Surface textures from photographs: every image of a folder becomes a "photo" texture of
// a World (texture.h samples it, tiled, like the procedural ones), and can be put on walls.

#include <filesystem>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "sim/world.h"

namespace exomap::sim {

// Which images to take and how large one copy of a photo is on a surface.
struct PhotoTextureOptions {
  std::string id_prefix = "photo_";  // texture ids are prefix + file stem, e.g. "photo_3"
  double tile_size_m = 2.0;          // metres covered by one copy of the image
  int max_images = 0;                // 0 = all
  int min_side_px = 64;              // smaller images are rejected as useless
};

// Adds one texture per readable .png/.jpg/.jpeg image of `folder` (sorted by file name),
// with absolute image paths, and returns their ids. Fails, naming the file, when the
// folder is missing, holds no image, an image cannot be decoded or an id is taken.
core::StatusOr<std::vector<std::string>> AddPhotoTextures(const std::filesystem::path& folder,
                                                          const PhotoTextureOptions& options,
                                                          World* world);

// Puts the photo textures on every `every_nth` wall (walls 0, n, 2n, ... in list order,
// cycling through `texture_ids`); other walls keep theirs. Returns the walls changed.
int ApplyPhotoTexturesToWalls(const std::vector<std::string>& texture_ids, int every_nth,
                              World* world);

}  // namespace exomap::sim
