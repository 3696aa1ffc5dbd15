// Export: the Nav2 map_server files and the PNG rendering are readable and say what the
// elevation map says.

#include "core/terrain/terrain_export.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <unistd.h>
#include <vector>

namespace exomap::core::terrain {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("exomap_terrain_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

// A 4 x 3 map: row 0 (lowest y) free, row 1 half blocked, row 2 unknown.
ElevationMap SmallMap() {
  ElevationMap map;
  map.grid = {Eigen::Vector2d(1.5, -2.0), 0.05, 4, 3};
  map.elevation = {0, 0, 0, 0, 0, 0.3f, 0.3f, 0, kUnknown, kUnknown, kUnknown, kUnknown};
  map.traversability = {1, 1, 0.9f, 1, 0.2f, 0, 0, 0.2f, kUnknown, kUnknown, kUnknown, kUnknown};
  return map;
}

TEST(TerrainExportTest, Nav2MapIsTrinaryPgmWithMatchingYaml) {
  const auto dir = TempDir("nav2");
  ASSERT_TRUE(WriteNav2Map(SmallMap(), dir.string(), "floor").ok());
  std::ifstream pgm(dir / "floor.pgm", std::ios::binary);
  std::string magic(2, '\0');
  pgm.read(magic.data(), 2);
  EXPECT_EQ(magic, "P5");  // binary PGM, as Nav2's map_server reads
  const cv::Mat loaded = cv::imread((dir / "floor.pgm").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(loaded.type(), CV_8UC1);
  ASSERT_EQ(loaded.cols, 4);
  ASSERT_EQ(loaded.rows, 3);
  // Image row 0 is the highest y: unknown; then half blocked; then free.
  const std::vector<uint8_t> expected = {205, 205, 205, 205, 0, 0, 0, 0, 254, 254, 254, 254};
  EXPECT_EQ(std::vector<uint8_t>(loaded.datastart, loaded.dataend), expected);

  std::ifstream yaml(dir / "floor.yaml");
  std::stringstream text;
  text << yaml.rdbuf();
  for (const char* line : {"image: floor.pgm", "mode: trinary", "resolution: 0.05", "origin: [1.5, -2, 0.0]",
                           "negate: 0", "occupied_thresh: 0.65", "free_thresh: 0.196"}) {
    EXPECT_NE(text.str().find(line), std::string::npos) << line << "\n" << text.str();
  }
  std::filesystem::remove_all(dir);
}

TEST(TerrainExportTest, PngShowsBothLayersSideBySide) {
  const auto dir = TempDir("png");
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "terrain.png").string();
  ASSERT_TRUE(WriteTerrainPng(SmallMap(), {{{1.5, -2.0}, {1.7, -1.9}}}, {}, file).ok());
  const cv::Mat image = cv::imread(file, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.rows, 3);
  EXPECT_EQ(image.cols, 2 * 4 + 10);
  std::filesystem::remove_all(dir);
}

TEST(TerrainExportTest, EmptyMapIsRefused) {
  EXPECT_FALSE(WriteNav2Map(ElevationMap(), TempDir("empty").string(), "x").ok());
}

}  // namespace
}  // namespace exomap::core::terrain
