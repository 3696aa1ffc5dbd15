#pragma once
// Surface textures for the renderer: procedural tiles (seeded, corner-rich so that ORB and
// SIFT find stable features) or a photograph, as image pyramids sampled in metres.
//
// A surface does not repeat one tile. Each cell of its tile grid takes its look from a hash
// of the cell and of the surface's key: one of kProceduralTileVariants tiles, maybe mirrored,
// shifted by any offset (wrapping). Places a tile apart therefore look different, and the
// same world gives the same pixels on every run. What still recurs: a cell shows all of its
// variant's content (cut in four at the wrap lines), so about one cell in 4 x variants is
// a rearranged twin of a given one; a photo has one image, so its content recurs every tile.
// Finer, with blocks_per_tile = b > 1: each of the b x b blocks of a cell shows one block
// of a variant (mirrored or not, reading only its own texels), so no two places share more
// than a block's content, at the price of sharp seams every tile/b that add corners of
// their own. (In the merge tests b = 4 gave fewer metre-scale wrong edges but more
// registrations of small far regions, which are accurate only to tenths of a metre.)

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <vector>

#include "core/common/status.h"
#include "sim/world.h"

namespace exomap::sim {

// Distinct tiles generated per procedural texture (different seeds, same type and colour).
inline constexpr int kProceduralTileVariants = 4;
// Blocks per tile side that choose their look independently (procedural textures).
inline constexpr int kProceduralBlocksPerTile = 1;

// A texture ready for sampling: each variant's level 0 covers tile_size_m x tile_size_m.
struct TextureImage {
  std::vector<std::vector<cv::Mat>> variants;  // pyramids of CV_8UC3 BGR, each level half
  double tile_size_m = 1.0;
  int blocks_per_tile = 1;      // block side = tile_size_m / blocks_per_tile
  bool aligned_blocks = false;  // true: a block shows one block of a tile (clamped at its
                                // edges); false: a window at any offset, wrapping
  uint32_t seed = 0;            // mixed into the choice of look

  // Bytes held by the pyramids.
  size_t MemoryBytes() const;
};

// Returns a procedural tile (CV_8UC3 BGR, size_px square) of type noise, brick, poster,
// checker or plain; the same texture always gives the same pixels.
cv::Mat MakeProceduralTile(const Texture& texture, int size_px);

// Builds the sampling pyramids of a texture: kProceduralTileVariants tiles for procedural
// types, sampled in `blocks_per_tile` blocks per tile side (a power of two up to 64);
// for "photo", the one image `image` (relative to `base_dir`), one block per tile. Errors
// name the texture and the file.
core::StatusOr<TextureImage> MakeTextureImage(const Texture& texture,
                                              const std::filesystem::path& base_dir,
                                              int size_px = 512,
                                              int blocks_per_tile = kProceduralBlocksPerTile);

// Samples the colour (BGR, 0..255) at surface coordinates (u, v) metres of the surface
// `surface_key` (mesh.h Face::surface_key), with a pixel footprint of `footprint_m` metres
// choosing the pyramid level (bilinear). Deterministic; valid for |u|, |v| below 1e12 m.
cv::Vec3f SampleTexture(const TextureImage& texture, double u, double v, double footprint_m,
                        uint32_t surface_key = 0);

}  // namespace exomap::sim
