// Surface textures do not repeat: places a tile apart, and different surfaces with the same
// texture, look different, while the same inputs always give the same colours.
#include "sim/texture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <string>
#include <vector>

#include "sim/mesh.h"
#include "tests/temp_dir.h"

namespace exomap::sim {
namespace {

constexpr double kFine = 1e-4;  // footprint in metres: samples level 0

Texture NoiseTexture() {
  Texture t;
  t.id = "wall";
  t.type = "noise";
  t.color = {205, 190, 165};
  t.seed = 51;
  t.tile_size_m = 1.6;
  return t;
}

// The two ways of sampling: whole tiles (the default) and blocks of a quarter tile.
constexpr int kBlockModes[] = {1, 4};

TextureImage Make(const Texture& t, const std::filesystem::path& base_dir = {},
                  int blocks_per_tile = kProceduralBlocksPerTile) {
  auto img = MakeTextureImage(t, base_dir, 512, blocks_per_tile);
  EXPECT_TRUE(img.ok()) << img.status().ToString();
  return img.ok() ? std::move(*img) : TextureImage{};
}

// Mean absolute difference (0..255, over channels) between the square patches of side
// `side` metres at (u0, v0) of surface key0 and (u1, v1) of key1, sampled on a 48 x 48 grid.
double PatchDifference(const TextureImage& tex, double u0, double v0, uint32_t key0, double u1,
                       double v1, uint32_t key1, double side) {
  constexpr int kGrid = 48;
  double sum = 0;
  for (int j = 0; j < kGrid; ++j) {
    for (int i = 0; i < kGrid; ++i) {
      const double du = side * (i + 0.5) / kGrid, dv = side * (j + 0.5) / kGrid;
      const cv::Vec3f a = SampleTexture(tex, u0 + du, v0 + dv, kFine, key0);
      const cv::Vec3f b = SampleTexture(tex, u1 + du, v1 + dv, kFine, key1);
      for (int c = 0; c < 3; ++c) sum += std::abs(a[c] - b[c]);
    }
  }
  return sum / (3.0 * kGrid * kGrid);
}

// Mean absolute difference of a patch from its own mean colour: how textured it is.
double PatchContrast(const TextureImage& tex, double u0, double v0, double side) {
  constexpr int kGrid = 48;
  std::vector<cv::Vec3f> samples;
  cv::Vec3f mean(0, 0, 0);
  for (int j = 0; j < kGrid; ++j) {
    for (int i = 0; i < kGrid; ++i) {
      samples.push_back(SampleTexture(tex, u0 + side * (i + 0.5) / kGrid,
                                      v0 + side * (j + 0.5) / kGrid, kFine, 7));
      mean += samples.back() / static_cast<float>(kGrid * kGrid);
    }
  }
  double sum = 0;
  for (const auto& s : samples) {
    for (int c = 0; c < 3; ++c) sum += std::abs(s[c] - mean[c]);
  }
  return sum / (3.0 * samples.size());
}

TEST(TextureTest, PlacesATileApartLookDifferent) {
  for (const int blocks : kBlockModes) {
    SCOPED_TRACE(::testing::Message() << blocks << " blocks per tile");
    const TextureImage tex = Make(NoiseTexture(), {}, blocks);
    const double tile = tex.tile_size_m;
    const double contrast = PatchContrast(tex, 0.3, 0.2, tile);
    ASSERT_GT(contrast, 10) << "the texture should be far from uniform";
    // A periodic tile gives exactly 0 here; unrelated patches differ about as much as a
    // patch differs from its mean colour.
    for (int k = 1; k <= 4; ++k) {
      EXPECT_GT(PatchDifference(tex, 0.3, 0.2, 7, 0.3 + k * tile, 0.2, 7, tile), 0.5 * contrast)
          << k << " tiles along u";
      EXPECT_GT(PatchDifference(tex, 0.3, 0.2, 7, 0.3, 0.2 + k * tile, 7, tile), 0.5 * contrast)
          << k << " tiles along v";
    }
    // One block's patch a tile further on shows another look too.
    const double block = tile / tex.blocks_per_tile;
    EXPECT_GT(PatchDifference(tex, 0, 0, 7, tile, 0, 7, block), 0.5 * contrast);
  }
}

TEST(TextureTest, SameInputsGiveTheSameColours) {
  const TextureImage a = Make(NoiseTexture()), b = Make(NoiseTexture());
  for (int i = 0; i < 500; ++i) {
    const double u = -37.1 + 0.173 * i, v = 5.3 - 0.091 * i, footprint = 1e-4 * (1 + i % 97);
    const uint32_t key = 1000u + i % 3;
    const cv::Vec3f first = SampleTexture(a, u, v, footprint, key);
    EXPECT_EQ(first, SampleTexture(a, u, v, footprint, key)) << i;
    EXPECT_EQ(first, SampleTexture(b, u, v, footprint, key)) << i;
  }
}

TEST(TextureTest, SurfacesWithTheSameTextureLookDifferent) {
  for (const int blocks : kBlockModes) {
    const TextureImage tex = Make(NoiseTexture(), {}, blocks);
    const double contrast = PatchContrast(tex, 0, 0, tex.tile_size_m);
    EXPECT_GT(PatchDifference(tex, 0, 0, 11, 0, 0, 12, tex.tile_size_m), 0.5 * contrast)
        << blocks << " blocks per tile";
    EXPECT_EQ(PatchDifference(tex, 0, 0, 11, 0, 0, 11, tex.tile_size_m), 0.0);
  }
}

TEST(TextureTest, EveryProceduralTypeVariesAndStaysInRange) {
  for (const std::string type : {"noise", "brick", "poster", "checker", "plain"}) {
    for (const int blocks : kBlockModes) {
      SCOPED_TRACE(::testing::Message() << blocks << " blocks per tile");
      Texture t = NoiseTexture();
      t.type = type;
      const TextureImage tex = Make(t, {}, blocks);
      ASSERT_EQ(tex.variants.size(), static_cast<size_t>(kProceduralTileVariants)) << type;
      const double d = PatchDifference(tex, 0.1, 0.1, 3, 0.1 + tex.tile_size_m, 0.1, 3, 1.6);
      EXPECT_GT(d, type == "plain" ? 0.2 : 5.0) << type;
      // Far, negative and block-border coordinates at every level read inside the images.
      for (double u : {-1e4 - 0.3, -1.6, -0.4, 0.0, 0.4, 1.6, 123.456, 1e5 + 0.7}) {
        for (double footprint : {1e-5, 3e-3, 0.02, 0.3, 10.0}) {
          const cv::Vec3f c = SampleTexture(tex, u, -u / 3, footprint, 99);
          for (int ch = 0; ch < 3; ++ch) {
            EXPECT_GE(c[ch], -0.01f) << type << " u " << u;  // bilinear weights: float rounding
            EXPECT_LE(c[ch], 255.01f) << type << " u " << u;
          }
        }
      }
    }
  }
}

TEST(TextureTest, BlocksPerTileMustBeAPowerOfTwo) {
  for (const int blocks : {0, 3, 128}) {
    EXPECT_EQ(MakeTextureImage(NoiseTexture(), {}, 512, blocks).status().code(),
              core::StatusCode::kInvalidArgument)
        << blocks;
  }
}

TEST(TextureTest, PhotoTilesAreMirroredAndShifted) {
  const exomap::testing::TempDir tmp;
  const std::filesystem::path& dir = tmp.path();
  cv::Mat photo(200, 300, CV_8UC3);
  for (int y = 0; y < photo.rows; ++y) {
    for (int x = 0; x < photo.cols; ++x) photo.at<cv::Vec3b>(y, x) = cv::Vec3b(x % 256, y, 90);
  }
  cv::circle(photo, {60, 50}, 30, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(photo, cv::Rect(180, 120, 70, 40), cv::Scalar(0, 0, 0), cv::FILLED);
  ASSERT_TRUE(cv::imwrite((dir / "photo.png").string(), photo));
  Texture t;
  t.id = "photo";
  t.type = "photo";
  t.image = "photo.png";
  t.tile_size_m = 2.0;
  const TextureImage tex = Make(t, dir);
  ASSERT_EQ(tex.variants.size(), 1u);
  EXPECT_GT(PatchDifference(tex, 0, 0, 5, 2.0, 0, 5, 2.0), 10);
  EXPECT_GT(PatchDifference(tex, 0, 0, 5, 0, 0, 6, 2.0), 10);
}

TEST(TextureTest, VariantsFitInTheMemoryOfTheOldFloatPyramid) {
  const TextureImage tex = Make(NoiseTexture());
  // The single-tile CV_32FC3 pyramid of 512 px this replaces held 512^2 * 12 * 4/3 bytes.
  const size_t old_float_pyramid = 512 * 512 * 12 * 4 / 3;
  EXPECT_LE(tex.MemoryBytes(), old_float_pyramid + 4096) << tex.MemoryBytes() << " bytes";
}

// Two parallel walls with the same texture and the same u range, and a wall's two sides,
// get different surface keys; both triangles of one face, and a wall's pieces around a
// door, share one.
TEST(SurfaceKeyTest, ParallelWallsDifferOneWallsPiecesAgree) {
  const auto world = ParseWorldYaml(R"(name: keys
textures:
  - {id: brick, type: brick, color: [170, 80, 60], seed: 2, tile_size_m: 1.2}
walls:
  - {from: [0, 0], to: [6, 0], texture: brick, openings: [{start: 2, end: 3, top: 2.1}]}
  - {from: [0, 3], to: [6, 3], texture: brick}
)",
                                    "keys world");
  ASSERT_TRUE(world.ok()) << world.status().ToString();
  const Mesh mesh = BuildMesh(*world);
  // Keys of the faces at y = 0.05 (wall 0, facing +y), y = 3.05 (wall 1, facing +y) and
  // y = -0.05 (wall 0, facing -y).
  std::set<uint32_t> front0, front1, back0;
  for (size_t t = 0; t < mesh.faces.size(); ++t) {
    const Face& f = mesh.faces[t];
    if (std::abs(f.normal.y()) < 0.99) continue;
    const float y = mesh.vertices[mesh.triangles[t][0]].y();
    if (std::abs(y - 0.05f) < 1e-4f) front0.insert(f.surface_key);
    if (std::abs(y - 3.05f) < 1e-4f) front1.insert(f.surface_key);
    if (std::abs(y + 0.05f) < 1e-4f) back0.insert(f.surface_key);
  }
  ASSERT_EQ(front0.size(), 1u) << "pieces of one wall face around its door share a key";
  ASSERT_EQ(front1.size(), 1u);
  ASSERT_EQ(back0.size(), 1u);
  EXPECT_NE(*front0.begin(), *front1.begin());
  EXPECT_NE(*front0.begin(), *back0.begin());
}

// An object's faces keep their keys when it moves (it looks the same in its new place);
// another object of the same shape gets other keys.
TEST(SurfaceKeyTest, MovedObjectKeepsItsKeys) {
  Object box;
  box.name = "crate";
  box.position = {1.0, 2.0, 0.0};
  box.size = {0.5, 0.4, 0.8};
  World w;
  Mesh here, there, other;
  AppendObjectMesh(w, box, 0, &here);
  Object moved = box;
  moved.position = {-3.3, 0.7, 0.0};
  moved.yaw = 0.9;
  AppendObjectMesh(w, moved, 0, &there);
  Object twin = box;
  twin.name = "crate2";
  AppendObjectMesh(w, twin, 1, &other);
  ASSERT_EQ(here.faces.size(), there.faces.size());
  ASSERT_EQ(here.faces.size(), other.faces.size());
  std::set<uint32_t> keys;
  for (size_t t = 0; t < here.faces.size(); ++t) {
    EXPECT_EQ(here.faces[t].surface_key, there.faces[t].surface_key) << t;
    EXPECT_NE(here.faces[t].surface_key, other.faces[t].surface_key) << t;
    keys.insert(here.faces[t].surface_key);
  }
  EXPECT_EQ(keys.size(), here.faces.size() / 2) << "one key per side of the box";
}

}  // namespace
}  // namespace exomap::sim
