#include "sim/import/sdf_import.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tests/missing_data.h"
#include "sim/world.h"
#include "tests/temp_dir.h"

namespace exomap::sim {
namespace {

namespace fs = std::filesystem;
const fs::path kData = exomap::testing::RealData();
using exomap::testing::ScratchDir;  // tests/temp_dir.h: removed when the test exits

void Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

TEST(SdfImportTest, NestedModelIncludeLinkAndCollisionPosesCompose) {
  const fs::path dir = ScratchDir("nested");
  // A chair model: one box collision offset inside a rotated link.
  Write(dir / "models" / "chair" / "model.sdf", R"(<?xml version="1.0"?>
<sdf version="1.6"><model name="chair">
  <pose>100 100 100 0 0 0</pose>
  <link name="seat"><pose>1 0 0 0 0 1.5707963267948966</pose>
    <collision name="c"><pose>0.5 0 0.25 0 0 0</pose>
      <geometry><box><size>0.4 0.2 0.5</size></box></geometry></collision>
  </link></model></sdf>)");
  Write(dir / "worlds" / "w.world", R"(<?xml version="1.0"?>
<sdf version="1.8"><world name="test">
  <include><uri>https://fuel.example/Ground Plane</uri></include>
  <model name="house"><pose>10 0 0 0 0 0</pose>
    <link name="Wall_1"><pose>0 2 0 0 0 0</pose>
      <collision name="wc"><pose>0 0 1.25 0 0 0</pose>
        <geometry><box><size>4 0.15 2.5</size></box></geometry></collision>
      <visual name="v"><geometry><box><size>9 9 9</size></box></geometry></visual>
    </link>
    <model name="room"><pose>0 0 0 0 0 1.5707963267948966</pose>
      <include><name>chair_a</name><uri>model://chair</uri><pose>2 0 0 0 0 0</pose></include>
      <link name="pole"><collision name="p"><pose>0 0 0.5 0 0 0</pose>
        <geometry><cylinder><radius>0.1</radius><length>1</length></cylinder></geometry>
      </collision></link>
      <link name="deco"><collision name="m"><geometry><mesh><uri>x.dae</uri></mesh></geometry>
      </collision></link>
    </model>
  </model></world></sdf>)");
  auto res = ImportSdfWorld(dir / "worlds" / "w.world", {});
  ASSERT_TRUE(res.ok()) << res.status().ToString();
  EXPECT_TRUE(ValidateWorld(res->world).ok()) << ValidateWorld(res->world).ToString();
  ASSERT_EQ(res->walls, 1);
  const Wall& wall = res->world.walls[0];
  // The slab extends thickness/2 past both ends of its segment (mesh.h): 8 .. 12 m in all.
  EXPECT_NEAR(std::min(wall.from.x(), wall.to.x()) - wall.thickness / 2, 8.0, 1e-9);
  EXPECT_NEAR(std::max(wall.from.x(), wall.to.x()) + wall.thickness / 2, 12.0, 1e-9);
  EXPECT_NEAR(wall.from.y(), 2.0, 1e-9);
  EXPECT_NEAR(wall.thickness, 0.15, 1e-9);
  EXPECT_NEAR(wall.base_z, 0.0, 1e-9);
  EXPECT_NEAR(wall.height, 2.5, 1e-9);
  ASSERT_EQ(res->objects, 2);  // chair box + pole; the visual box is ignored
  const Object* chair = nullptr;
  const Object* pole = nullptr;
  for (const Object& o : res->world.objects) {
    if (o.name == "house/room/chair_a/seat/c") chair = &o;
    if (o.name == "house/room/pole/p") pole = &o;
  }
  ASSERT_NE(chair, nullptr);
  ASSERT_NE(pole, nullptr);
  // house (10,0) * room yaw 90 * include (2,0) [replaces chair's own pose] * link (1,0) yaw 90
  // * collision (0.5, 0, 0.25): x = 10 + 0, y = 0 + 2 + 1, then link yaw 180 total: -0.5 in x.
  EXPECT_NEAR(chair->position.x(), 9.5, 1e-9);
  EXPECT_NEAR(chair->position.y(), 3.0, 1e-9);
  EXPECT_NEAR(chair->position.z(), 0.0, 1e-9);  // bottom of the box
  EXPECT_NEAR(std::abs(std::remainder(chair->yaw, 2 * M_PI)), M_PI, 1e-9);
  EXPECT_EQ(pole->kind, "cylinder");
  EXPECT_NEAR(pole->size.x(), 0.2, 1e-12);
  EXPECT_NEAR(pole->position.x(), 10.0, 1e-9);
  ASSERT_EQ(res->skipped.size(), 2u);  // the fuel include and the mesh
}

TEST(SdfImportTest, TiltedBoxBecomesItsBoundingBox) {
  const fs::path dir = ScratchDir("tilt");
  Write(dir / "m.sdf", R"(<sdf version="1.6"><model name="m"><link name="l">
    <pose>0 0 1 0.7853981633974483 0 0</pose>
    <collision name="c"><geometry><box><size>1 1 1</size></box></geometry></collision>
    </link></model></sdf>)");
  auto res = ImportSdfWorld(dir / "m.sdf", {});
  ASSERT_TRUE(res.ok()) << res.status().ToString();
  ASSERT_EQ(res->objects, 1);
  EXPECT_EQ(res->tilted, 1);
  EXPECT_NEAR(res->world.objects[0].size.y(), std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(res->world.objects[0].position.z(), 1 - std::sqrt(0.5), 1e-9);
}

TEST(SdfImportTest, MalformedInputNamesFileAndLine) {
  const fs::path dir = ScratchDir("bad");
  Write(dir / "a.sdf", "<sdf><model name='m'><link name='l'>\n<pose>1 2 3</pose></link></model></sdf>");
  auto a = ImportSdfWorld(dir / "a.sdf", {});
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("a.sdf:2"), std::string::npos) << a.status().message();
  Write(dir / "tags.sdf", "<sdf><model name='m'>\n<link name='l'>\n</model></sdf>");
  auto tags = ImportSdfWorld(dir / "tags.sdf", {});
  ASSERT_FALSE(tags.ok());
  // The line of the element left open, which the closing tag mismatches.
  EXPECT_NE(tags.status().message().find("tags.sdf:2: not well-formed XML"), std::string::npos)
      << tags.status().message();
  EXPECT_NE(tags.status().message().find("link"), std::string::npos) << tags.status().message();
  Write(dir / "root.sdf", "<world name='w'/>");
  auto root = ImportSdfWorld(dir / "root.sdf", {});
  ASSERT_FALSE(root.ok());
  EXPECT_NE(root.status().message().find("root element is <world>"), std::string::npos);
  Write(dir / "b.sdf", "<sdf><model name='m'><link name='l'><collision name='c'><geometry>"
                       "<box><size>1 -1 1</size></box></geometry></collision></link></model></sdf>");
  EXPECT_FALSE(ImportSdfWorld(dir / "b.sdf", {}).ok());
  Write(dir / "c.sdf", "<sdf><world name='w'><include><uri>model://nowhere</uri></include>"
                       "</world></sdf>");
  auto c = ImportSdfWorld(dir / "c.sdf", {});
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("model://nowhere not found"), std::string::npos);
  Write(dir / "d.sdf", "<world/>");
  EXPECT_FALSE(ImportSdfWorld(dir / "d.sdf", {}).ok());
  EXPECT_EQ(ImportSdfWorld(dir / "none.sdf", {}).status().code(), core::StatusCode::kNotFound);
}

TEST(SdfImportTest, Turtlebot3HouseImportsWallsFurnitureAndLabels) {
  const fs::path world = kData / "worlds/turtlebot3_house/worlds/turtlebot3_house.world";
  const std::string missing = exomap::testing::MissingData({world});
  if (!missing.empty()) GTEST_SKIP() << missing << "; skipping the house import";
  SdfImportOptions opt;
  opt.labels = fs::path(EXOMAP_SOURCE_DIR) / "sim/scenarios/house/labels.yaml";
  auto res = ImportSdfWorld(world, opt);
  ASSERT_TRUE(res.ok()) << res.status().ToString();
  EXPECT_TRUE(ValidateWorld(res->world).ok()) << ValidateWorld(res->world).ToString();
  EXPECT_GE(res->walls, 21);      // 21 wall links, several with door gaps in pieces
  EXPECT_GE(res->objects, 20);    // bookshelves, cabinets, tables as their collision boxes
  // The house spans roughly 15 x 10 m.
  const auto& floor = res->world.rooms.back().floor;
  EXPECT_GT(floor[2].x() - floor[0].x(), 8.0);
  EXPECT_LT(floor[2].x() - floor[0].x(), 25.0);
  for (const Wall& w : res->world.walls) {
    EXPECT_GE(w.base_z, -1e-6);
    EXPECT_LE(w.base_z + w.height, 2.5 + 1e-6);
  }
  int labelled = 0;
  for (const Room& r : res->world.rooms) labelled += !r.label.empty();
  EXPECT_GE(labelled, 4);
}

}  // namespace
}  // namespace exomap::sim
