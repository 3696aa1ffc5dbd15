#include "sim/texture.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>

namespace exomap::sim {
namespace {

// Deterministic hash of integer lattice coordinates to [0, 1).
double Hash01(uint32_t seed, int x, int y) {
  uint64_t h = seed * 0x9E3779B97F4A7C15ull ^ (static_cast<uint64_t>(x) * 0xC2B2AE3D27D4EB4Full) ^
               (static_cast<uint64_t>(y) * 0x165667B19E3779F9ull);
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  return static_cast<double>(h >> 11) / static_cast<double>(1ull << 53);
}

// A 64-bit finaliser (splitmix64): every input bit affects every output bit.
uint64_t MixBits(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// The corner values of value noise with `period` cells across the tile (wrapping).
struct NoiseLattice {
  int period = 1;
  std::vector<double> values;  // Hash01 of each corner, row-major

  NoiseLattice(uint32_t seed, int cells) : period(cells), values(cells * cells) {
    for (int j = 0; j < cells; ++j) {
      for (int i = 0; i < cells; ++i) values[j * cells + i] = Hash01(seed, i, j);
    }
  }
  // The value at corner (i, j), i and j >= 0.
  double At(int i, int j) const { return values[(j % period) * period + i % period]; }
};

// Value noise at (x, y) >= 0 in lattice cells, wrapping at the tile edge.
double ValueNoise(const NoiseLattice& lattice, double x, double y) {
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  auto h = [&](int i, int j) { return lattice.At(i, j); };
  const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  const double a = h(x0, y0) + sx * (h(x0 + 1, y0) - h(x0, y0));
  const double b = h(x0, y0 + 1) + sx * (h(x0 + 1, y0 + 1) - h(x0, y0 + 1));
  return a + sy * (b - a);
}

cv::Scalar Jitter(const Texture& t, std::mt19937& rng, double amount) {
  std::uniform_real_distribution<double> d(-amount, amount);
  auto c = [&](double v) { return std::clamp(v + d(rng), 0.0, 255.0); };
  return cv::Scalar(c(t.color.z()), c(t.color.y()), c(t.color.x()));  // BGR
}

// Scales each pixel's brightness by 1 + amplitude * (four octaves of value noise).
void AddFractalNoise(cv::Mat* img, uint32_t seed, double amplitude) {
  const int n = img->rows;
  std::vector<NoiseLattice> octaves;
  for (int o = 0, period = 8; o < 4; ++o, period *= 2) octaves.emplace_back(seed + o, period);
  for (int y = 0; y < n; ++y) {
    auto* row = img->ptr<cv::Vec3b>(y);
    for (int x = 0; x < n; ++x) {
      double v = 0, w = 0.5;
      for (int o = 0; o < 4; ++o, w *= 0.5) {
        const int period = octaves[o].period;
        v += w * (ValueNoise(octaves[o], x * period / double(n), y * period / double(n)) - 0.5);
      }
      for (int c = 0; c < 3; ++c) {
        row[x][c] = cv::saturate_cast<uchar>(row[x][c] * (1.0 + amplitude * 2 * v));
      }
    }
  }
}

void DrawShapes(cv::Mat* img, const Texture& t, std::mt19937& rng, int count, bool text) {
  const int n = img->rows;
  std::uniform_int_distribution<int> pos(0, n - 1), sz(n / 40, n / 8), kind(0, 3);
  std::uniform_int_distribution<int> grey(0, 255);
  for (int i = 0; i < count; ++i) {
    const cv::Point p(pos(rng), pos(rng));
    const cv::Scalar c =
        (i % 3 == 0) ? cv::Scalar(grey(rng), grey(rng), grey(rng)) : Jitter(t, rng, 110);
    const int k = kind(rng);
    if (k == 0) {
      cv::rectangle(*img, cv::Rect(p.x, p.y, sz(rng), sz(rng)), c, cv::FILLED);
    } else if (k == 1) {
      cv::circle(*img, p, sz(rng) / 2, c, cv::FILLED, cv::LINE_AA);
    } else if (k == 2) {
      std::vector<cv::Point> tri = {p, p + cv::Point(sz(rng), sz(rng) / 3),
                                    p + cv::Point(sz(rng) / 4, sz(rng))};
      cv::fillConvexPoly(*img, tri, c, cv::LINE_AA);
    } else if (text) {
      std::string s;
      for (int j = 0; j < 4; ++j) s += static_cast<char>('A' + pos(rng) % 26);
      cv::putText(*img, s, p, cv::FONT_HERSHEY_SIMPLEX, 0.6 + (pos(rng) % 10) / 10.0, c, 2);
    } else {
      cv::line(*img, p, cv::Point(pos(rng), pos(rng)), c, 2 + pos(rng) % 4);
    }
  }
}

void DrawBricks(cv::Mat* img, const Texture& t, std::mt19937& rng) {
  const int n = img->rows, rows = 8, cols = 4, mortar = std::max(2, n / 128);
  img->setTo(cv::Scalar(200, 205, 210));
  const int bh = n / rows, bw = n / cols;
  for (int r = 0; r < rows; ++r) {
    const int off = (r % 2) ? bw / 2 : 0;
    for (int c = -1; c < cols; ++c) {
      cv::Rect rect(c * bw + off + mortar, r * bh + mortar, bw - 2 * mortar, bh - 2 * mortar);
      cv::rectangle(*img, rect & cv::Rect(0, 0, n, n), Jitter(t, rng, 60), cv::FILLED);
    }
  }
}

}  // namespace

cv::Mat MakeProceduralTile(const Texture& t, int size_px) {
  cv::Mat img(size_px, size_px, CV_8UC3);
  std::mt19937 rng(t.seed * 2654435761u + 12345u);
  if (t.type == "brick") {
    DrawBricks(&img, t, rng);
    AddFractalNoise(&img, t.seed, 0.25);
  } else if (t.type == "poster") {
    img.setTo(cv::Scalar(235, 235, 235));
    DrawShapes(&img, t, rng, 140, true);
  } else if (t.type == "checker") {
    const int cells = 8, cs = size_px / cells;
    for (int j = 0; j < cells; ++j) {
      for (int i = 0; i < cells; ++i) {
        const cv::Scalar c = ((i + j) % 2) ? Jitter(t, rng, 30) : cv::Scalar(40, 40, 40);
        cv::rectangle(img, cv::Rect(i * cs, j * cs, cs, cs), c, cv::FILLED);
      }
    }
    AddFractalNoise(&img, t.seed, 0.15);
  } else if (t.type == "plain") {
    img.setTo(cv::Scalar(t.color.z(), t.color.y(), t.color.x()));
    AddFractalNoise(&img, t.seed, 0.02);
  } else {  // "noise" and unknown types
    img.setTo(cv::Scalar(t.color.z(), t.color.y(), t.color.x()));
    AddFractalNoise(&img, t.seed, 0.45);
    DrawShapes(&img, t, rng, 90, false);
  }
  return img;
}

namespace {

// The texture with the seed of tile variant `k` (variant 0 keeps the texture's own seed).
Texture VariantOf(const Texture& t, int k) {
  Texture v = t;
  if (k > 0) v.seed = static_cast<uint32_t>(MixBits(t.seed + 0x51ED27u * k) >> 32);
  return v;
}

// Level 0 and its halvings, down to 4 pixels, as CV_8UC3.
std::vector<cv::Mat> MakePyramid(const cv::Mat& tile) {
  std::vector<cv::Mat> levels = {tile};
  while (levels.back().rows > 4) {
    cv::Mat next;
    cv::resize(levels.back(), next, levels.back().size() / 2, 0, 0, cv::INTER_AREA);
    levels.push_back(next);
  }
  return levels;
}

// How one block of a surface looks: a place in one variant's tile, maybe mirrored.
struct BlockLook {
  int variant = 0;
  bool mirror_u = false, mirror_v = false;
  double source_u = 0, source_v = 0;  // where the block starts in the tile, in tiles (0..1)
};

// The look of block (i, j) of surface `key`: a pure function of its arguments.
BlockLook LookOfBlock(const TextureImage& tex, uint32_t key, int64_t i, int64_t j) {
  uint64_t h = (tex.seed ^ (static_cast<uint64_t>(key) << 32)) +
               static_cast<uint64_t>(i) * 0x9E3779B97F4A7C15ull +
               static_cast<uint64_t>(j) * 0xC2B2AE3D27D4EB4Full;
  h = (h ^ (h >> 31)) * 0xBF58476D1CE4E5B9ull;  // one splitmix64 round: cheap, well mixed
  h ^= h >> 29;
  BlockLook look;
  look.variant = static_cast<int>(((h & 0xFFFF) * tex.variants.size()) >> 16);
  look.mirror_u = (h >> 16) & 1;
  look.mirror_v = (h >> 17) & 1;
  const uint64_t ru = (h >> 24) & 0xFFFFF, rv = (h >> 44) & 0xFFFFF;  // 20 bits each
  if (tex.aligned_blocks) {  // keeps brick courses and checker squares whole
    const uint64_t b = tex.blocks_per_tile;
    look.source_u = static_cast<double>((ru * b) >> 20) / b;
    look.source_v = static_cast<double>((rv * b) >> 20) / b;
  } else {
    look.source_u = static_cast<double>(ru) / (1 << 20);
    look.source_v = static_cast<double>(rv) / (1 << 20);
  }
  return look;
}

// Returns floor(x) for |x| < 2^62, cheaper than std::floor without SSE 4.1.
int64_t FloorToInt(double x) {
  const int64_t t = static_cast<int64_t>(x);
  return t - (x < static_cast<double>(t));
}

// Returns x in [-n, 2n) moved into [0, n) by whole periods n.
double WrapOnce(double x, int n) {
  if (x < 0) return x + n;
  return x >= n ? x - n : x;
}

// Bilinear blend of texels (x0 | x1, y0 | y1) of a CV_8UC3 image with weights fx, fy.
cv::Vec3f Bilinear(const cv::Mat& img, int x0, int x1, int y0, int y1, float fx, float fy) {
  const uchar* r0 = img.ptr<uchar>(y0);
  const uchar* r1 = img.ptr<uchar>(y1);
  const uchar *p00 = r0 + 3 * x0, *p01 = r0 + 3 * x1, *p10 = r1 + 3 * x0, *p11 = r1 + 3 * x1;
  const float w00 = (1 - fx) * (1 - fy), w01 = fx * (1 - fy), w10 = (1 - fx) * fy, w11 = fx * fy;
  cv::Vec3f out;
  for (int c = 0; c < 3; ++c) {
    out[c] = w00 * p00[c] + w01 * p01[c] + w10 * p10[c] + w11 * p11[c];
  }
  return out;
}

// Bilinear sample of a square CV_8UC3 image at pixel coordinates (x, y) in [-n, 2n) (n its
// side), wrapping at the edges.
cv::Vec3f SampleWrapped(const cv::Mat& img, double x, double y) {
  const int n = img.rows;
  x = WrapOnce(x, n);
  y = WrapOnce(y, n);
  const int x0 = std::min(static_cast<int>(x), n - 1), y0 = std::min(static_cast<int>(y), n - 1);
  const int x1 = x0 + 1 < n ? x0 + 1 : 0, y1 = y0 + 1 < n ? y0 + 1 : 0;
  return Bilinear(img, x0, x1, y0, y1, static_cast<float>(x - x0), static_cast<float>(y - y0));
}

// Bilinear sample at pixel coordinates (x, y) that reads only the square of texels from
// (lo_x, lo_y) of side `side` (clamping to its edge), so that a block's colours never
// bleed into the surface block beside it, at any pyramid level.
cv::Vec3f SampleClamped(const cv::Mat& img, double x, double y, int lo_x, int lo_y, int side) {
  const int64_t fx0 = FloorToInt(x), fy0 = FloorToInt(y);
  auto clamp = [&](int64_t i, int lo) {
    return static_cast<int>(std::clamp<int64_t>(i, lo, lo + side - 1));
  };
  return Bilinear(img, clamp(fx0, lo_x), clamp(fx0 + 1, lo_x), clamp(fy0, lo_y),
                  clamp(fy0 + 1, lo_y), static_cast<float>(x - fx0), static_cast<float>(y - fy0));
}

}  // namespace

size_t TextureImage::MemoryBytes() const {
  size_t bytes = 0;
  for (const auto& pyramid : variants) {
    for (const cv::Mat& level : pyramid) bytes += level.total() * level.elemSize();
  }
  return bytes;
}

core::StatusOr<TextureImage> MakeTextureImage(const Texture& texture,
                                              const std::filesystem::path& base_dir, int size_px,
                                              int blocks_per_tile) {
  if (blocks_per_tile < 1 || blocks_per_tile > 64 || (blocks_per_tile & (blocks_per_tile - 1))) {
    return core::InvalidArgument("texture '" + texture.id + "': blocks per tile " +
                                 std::to_string(blocks_per_tile) + " is not a power of two <= 64");
  }
  try {
    TextureImage out;
    out.tile_size_m = texture.tile_size_m;
    out.seed = texture.seed;
    if (texture.type == "photo") {
      const auto path = base_dir / texture.image;
      cv::Mat tile = cv::imread(path.string(), cv::IMREAD_COLOR);
      if (tile.empty()) {
        return core::NotFound("texture '" + texture.id + "': cannot read image " + path.string());
      }
      cv::resize(tile, tile, cv::Size(size_px, size_px), 0, 0, cv::INTER_AREA);
      // One image only: every tile is it, mirrored and shifted (wrapping) per tile, so that
      // no two tiles line up; its features still recur every tile, unlike procedural ones.
      out.variants.push_back(MakePyramid(tile));
    } else {
      for (int k = 0; k < kProceduralTileVariants; ++k) {
        out.variants.push_back(MakePyramid(MakeProceduralTile(VariantOf(texture, k), size_px)));
      }
      out.blocks_per_tile = blocks_per_tile;
      out.aligned_blocks = blocks_per_tile > 1;
    }
    return out;
  } catch (const cv::Exception& e) {
    return core::Internal("texture '" + texture.id + "': OpenCV failed: " + e.what());
  }
}

cv::Vec3f SampleTexture(const TextureImage& tex, double u, double v, double footprint_m,
                        uint32_t surface_key) {
  const std::vector<cv::Mat>& first = tex.variants[0];
  const double texel = tex.tile_size_m / first[0].rows;
  int level = 0;
  if (footprint_m > texel) {
    level = std::min(static_cast<int>(std::log2(footprint_m / texel)),
                     static_cast<int>(first.size()) - 1);
  }
  const double blocks_per_m = tex.blocks_per_tile / tex.tile_size_m;
  const double bu = u * blocks_per_m, bv = v * blocks_per_m;
  const int64_t cell_u = FloorToInt(bu), cell_v = FloorToInt(bv);
  const BlockLook look = LookOfBlock(tex, surface_key, cell_u, cell_v);
  const double in_u = bu - cell_u, in_v = bv - cell_v;  // 0..1 across the block
  const cv::Mat& img = tex.variants[look.variant][level];
  const int n = img.rows, block_px = std::max(1, n / tex.blocks_per_tile);
  const double x0 = look.source_u * n, y0 = look.source_v * n;  // the source block's corner
  const double x = x0 + (look.mirror_u ? 1 - in_u : in_u) * block_px - 0.5;
  const double y = y0 + (look.mirror_v ? 1 - in_v : in_v) * block_px - 0.5;
  if (!tex.aligned_blocks) return SampleWrapped(img, x, y);
  const int last = n - block_px;  // levels smaller than blocks_per_tile: blocks of 1 texel
  return SampleClamped(img, x, y, std::min(static_cast<int>(x0 + 0.5), last),
                       std::min(static_cast<int>(y0 + 0.5), last), block_px);
}

}  // namespace exomap::sim
