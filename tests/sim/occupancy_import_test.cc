#include "sim/import/occupancy_import.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sim/import/place_labels.h"
#include "sim/world.h"
#include "tests/missing_data.h"
#include "tests/temp_dir.h"

namespace exomap::sim {
namespace {

const std::filesystem::path kData = exomap::testing::RealData();

// A grey image from rows of '#' (occupied, 0) and '.' (free, 254).
cv::Mat MapImage(const std::vector<std::string>& rows) {
  cv::Mat image(static_cast<int>(rows.size()), static_cast<int>(rows[0].size()), CV_8UC1);
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) image.at<uint8_t>(r, c) = rows[r][c] == '#' ? 0 : 254;
  }
  return image;
}

// `image` written by OpenCV as a binary PGM file in a scratch folder, as map_server saves.
std::filesystem::path WrittenPgm(const cv::Mat& image, const std::string& name) {
  const std::filesystem::path path = exomap::testing::ScratchDir("occupancy-" + name) / (name + ".pgm");
  EXPECT_TRUE(cv::imwrite(path.string(), image, {cv::IMWRITE_PXM_BINARY, 1}));
  return path;
}

// True when (x, y) lies inside the footprint of a wall slab.
bool InsideWall(const Wall& w, double x, double y) {
  const Eigen::Vector2d d = w.to - w.from, p = Eigen::Vector2d(x, y) - w.from;
  const double len = d.norm(), along = p.dot(d) / len;
  const double across = std::abs(d.x() * p.y() - d.y() * p.x()) / len;
  // The slab extends thickness/2 past both ends of its segment (mesh.h).
  return along >= -w.thickness / 2 && along <= len + w.thickness / 2 && across <= w.thickness / 2;
}

bool Covered(const World& world, double x, double y) {
  for (const Wall& w : world.walls) {
    if (InsideWall(w, x, y)) return true;
  }
  return false;
}

TEST(OccupancyImportTest, WallsCoverExactlyTheOccupiedCellsWithFewRectangles) {
  const std::vector<std::string> rows = {
      "##########",  // top row: y in [0.9, 1.0) at 0.1 m cells
      "#........#",
      "#..###...#",
      "#..###...#",
      "#........#",
      "##########"};
  auto img = ReadOccupancyImage(WrittenPgm(MapImage(rows), "room"));
  ASSERT_TRUE(img.ok()) << img.status().ToString();
  OccupancyImportOptions opt;
  opt.resolution = 0.1;
  opt.origin = {2.0, -1.0};
  opt.ceiling_z = 2.4;
  auto res = ImportOccupancyImage(*img, opt);
  ASSERT_TRUE(res.ok()) << res.status().ToString();
  EXPECT_TRUE(ValidateWorld(res->world).ok()) << ValidateWorld(res->world).ToString();
  // Top, bottom, two side strips and one merged 3x2 block.
  EXPECT_EQ(res->rectangles, 5);
  EXPECT_EQ(res->occupied_cells, 10 + 10 + 4 * 2 + 6);
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t c = 0; c < rows[r].size(); ++c) {
      const double x = 2.0 + (c + 0.5) * 0.1;
      const double y = -1.0 + (rows.size() - r - 0.5) * 0.1;  // row 0 is the top
      EXPECT_EQ(Covered(res->world, x, y), rows[r][c] == '#') << "cell r" << r << " c" << c;
    }
  }
  for (const Wall& w : res->world.walls) {
    EXPECT_DOUBLE_EQ(w.base_z, 0.0);
    EXPECT_DOUBLE_EQ(w.height, 2.4);
  }
  ASSERT_FALSE(res->world.rooms.empty());
  const Room& floor = res->world.rooms.back();
  EXPECT_TRUE(floor.has_floor && floor.has_ceiling);
  EXPECT_DOUBLE_EQ(floor.ceiling_z, 2.4);
}

TEST(OccupancyImportTest, BinaryPgmAndSpeckRemoval) {
  const auto pgm = WrittenPgm(MapImage({"#...", "...#", "..##"}), "specks");
  auto img = ReadOccupancyImage(pgm);
  ASSERT_TRUE(img.ok()) << img.status().ToString();
  OccupancyImportOptions opt;
  opt.min_component_cells = 2;  // the lone corner cell goes, the 3-cell blob stays
  auto res = ImportOccupancyImage(*img, opt);
  ASSERT_TRUE(res.ok());
  EXPECT_EQ(res->dropped_cells, 1);
  EXPECT_EQ(res->occupied_cells, 3);
  EXPECT_FALSE(Covered(res->world, 0.025, 0.125));  // the removed speck (row 0, col 0)
}

TEST(OccupancyImportTest, AsciiPgmWithCommentAndSmallMaxvalIsScaled) {
  auto img = DecodeOccupancyImage("P2\n# a map\n2 1\n100\n50 100\n", "p2.pgm");
  ASSERT_TRUE(img.ok()) << img.status().ToString();
  ASSERT_EQ(img->pixels.size(), 2u);
  EXPECT_EQ(img->max_value, 255);
  EXPECT_NEAR(img->pixels[0], 127, 1);  // half of maxval 100: half occupied
  EXPECT_EQ(img->pixels[1], 255);
}

TEST(OccupancyImportTest, MalformedInputGivesClearErrors) {
  const auto colour = DecodeOccupancyImage("P6\n1 1\n255\nxyz", "a.pgm");
  ASSERT_FALSE(colour.ok());
  EXPECT_NE(colour.status().message().find("a.pgm: has 3 channels"), std::string::npos)
      << colour.status().message();
  EXPECT_FALSE(DecodeOccupancyImage("P5\n10 10\n255\nabc", "t.pgm").ok());  // truncated
  EXPECT_FALSE(DecodeOccupancyImage("P2\n2 1\n255\n0", "s.pgm").ok());      // missing pixel
  EXPECT_FALSE(DecodeOccupancyImage("P2\n2 1\n255\n0 300", "m.pgm").ok());  // above maxval
  EXPECT_FALSE(DecodeOccupancyImage("P5\n0 4\n255\n", "z.pgm").ok());
  EXPECT_FALSE(DecodeOccupancyImage("", "empty.pgm").ok());
  EXPECT_EQ(ReadOccupancyImage("/nonexistent.pgm").status().code(), core::StatusCode::kNotFound);
  OccupancyImportOptions bad;
  bad.resolution = 0;
  auto img = DecodeOccupancyImage("P2\n1 1\n255\n0\n", "one");
  ASSERT_TRUE(img.ok());
  EXPECT_FALSE(ImportOccupancyImage(*img, bad).ok());
}

TEST(PlaceLabelsTest, ParsesListsAndRejectsBadRectangles) {
  auto ok = ParsePlaceLabels(
      "rooms:\n  - {label: office, name: o1, min: [0, 0], max: [2, 3]}\n"
      "  - {label: corridor, min: [2, 0], max: [8, 1]}\n",
      "l.yaml");
  ASSERT_TRUE(ok.ok()) << ok.status().ToString();
  ASSERT_EQ(ok->size(), 2u);
  EXPECT_EQ((*ok)[1].name, "corridor");  // name defaults to the label
  World w;
  w.rooms = RoomsFromLabels(*ok, 0, 2.5);
  ASSERT_NE(RoomAt(w, {1, 1}), nullptr);
  EXPECT_EQ(RoomAt(w, {1, 1})->label, "office");
  EXPECT_EQ(RoomAt(w, {5, 0.5})->label, "corridor");
  EXPECT_EQ(RoomAt(w, {5, 5}), nullptr);

  auto inverted = ParsePlaceLabels("- {label: a, min: [1, 1], max: [0, 2]}", "bad.yaml");
  ASSERT_FALSE(inverted.ok());
  EXPECT_NE(inverted.status().message().find("bad.yaml: rooms[0]"), std::string::npos);
  EXPECT_FALSE(ParsePlaceLabels("- {label: a, min: [1], max: [2, 2]}", "x").ok());
  EXPECT_FALSE(ParsePlaceLabels("- {name: a, min: [0, 0], max: [2, 2]}", "x").ok());
  EXPECT_FALSE(ParsePlaceLabels("[unclosed", "x").ok());
  EXPECT_FALSE(ParsePlaceLabels(
      "- {label: a, min: [0, 0], max: [1, 1]}\n- {label: a, min: [0, 0], max: [1, 1]}", "x").ok());
}

TEST(OccupancyImportTest, WillowBuildingImportsWithLabels) {
  const auto pgm = kData / "worlds" / "willow" / "willow-full-0.05.pgm";
  const std::string missing = exomap::testing::MissingData({pgm});
  if (!missing.empty()) GTEST_SKIP() << missing << "; skipping the Willow import";
  OccupancyImportOptions opt;
  opt.labels = std::filesystem::path(EXOMAP_SOURCE_DIR) / "sim/scenarios/willow/labels.yaml";
  opt.min_component_cells = 4;
  opt.occupied_threshold = 0.4;  // this map's walls are grey (docs/simulator.md)
  auto res = ImportOccupancyMap(pgm, opt);
  ASSERT_TRUE(res.ok()) << res.status().ToString();
  EXPECT_EQ(res->width, 1165);
  EXPECT_EQ(res->height, 945);
  EXPECT_TRUE(ValidateWorld(res->world).ok()) << ValidateWorld(res->world).ToString();
  // The merge keeps the building to far fewer walls than occupied cells (thin, jagged
  // walls limit it: about 3.4 cells per wall here).
  EXPECT_GT(res->occupied_cells, 20000);
  EXPECT_LT(res->rectangles * 3, res->occupied_cells);
  // Every labelled room's centre is free floor (labels were drawn on the map).
  int labelled = 0;
  for (const Room& room : res->world.rooms) {
    if (room.label.empty()) continue;
    ++labelled;
    const Eigen::Vector2d c = 0.5 * (room.floor[0] + room.floor[2]);
    EXPECT_FALSE(Covered(res->world, c.x(), c.y())) << room.name << " centre is inside a wall";
    EXPECT_EQ(RoomAt(res->world, c)->name, room.name);
  }
  EXPECT_GE(labelled, 4);
}

}  // namespace
}  // namespace exomap::sim
