#include "sim/textures_photo.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/missing_data.h"
#include "sim/renderer.h"
#include "sim/texture.h"
#include "sim/world.h"
#include "tests/temp_dir.h"

namespace exomap::sim {
namespace {

namespace fs = std::filesystem;
const fs::path kData = exomap::testing::RealData();
using exomap::testing::ScratchDir;  // tests/temp_dir.h: removed when the test exits

// A 4 x 4 m room whose four walls all carry `texture`.
World BoxRoom(const std::string& texture) {
  World w;
  w.name = "box";
  w.textures.push_back({"grey", "plain", {128, 128, 128}, 0, 1.0, ""});
  w.default_texture = "grey";
  Room r;
  r.name = "room";
  r.label = "room";
  r.floor = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  r.ceiling_z = 2.5;
  w.rooms.push_back(r);
  const Eigen::Vector2d c[4] = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  for (int i = 0; i < 4; ++i) {
    Wall wall;
    wall.from = c[i];
    wall.to = c[(i + 1) % 4];
    wall.height = 2.5;
    wall.texture = texture;
    w.walls.push_back(wall);
  }
  return w;
}

TEST(PhotoTexturesTest, AddsSortedValidTexturesThatSampleLikeTheImage) {
  const fs::path dir = ScratchDir("synthetic");
  cv::Mat red(100, 100, CV_8UC3, cv::Scalar(0, 0, 255)), blue(80, 120, CV_8UC3, cv::Scalar(255, 0, 0));
  cv::imwrite((dir / "b_red.png").string(), red);
  cv::imwrite((dir / "a_blue.jpg").string(), blue);
  std::ofstream(dir / "notes.txt") << "not an image";
  World w = BoxRoom("");
  auto ids = AddPhotoTextures(dir, {}, &w);
  ASSERT_TRUE(ids.ok()) << ids.status().ToString();
  ASSERT_EQ(*ids, (std::vector<std::string>{"photo_a_blue", "photo_b_red"}));
  EXPECT_EQ(ApplyPhotoTexturesToWalls(*ids, 2, &w), 2);  // walls 0 and 2
  EXPECT_EQ(w.walls[0].texture, "photo_a_blue");
  EXPECT_EQ(w.walls[1].texture, "");
  EXPECT_EQ(w.walls[2].texture, "photo_b_red");
  EXPECT_TRUE(ValidateWorld(w).ok()) << ValidateWorld(w).ToString();
  const Texture* t = FindTexture(w, "photo_b_red");
  ASSERT_NE(t, nullptr);
  auto img = MakeTextureImage(*t, w.base_dir);
  ASSERT_TRUE(img.ok()) << img.status().ToString();
  const cv::Vec3f px = SampleTexture(*img, 0.5, 0.5, 0.01);
  EXPECT_GT(px[2], 200);  // red channel of BGR
  EXPECT_LT(px[0], 50);
  // Adding the same folder twice collides on ids instead of silently duplicating.
  EXPECT_EQ(AddPhotoTextures(dir, {}, &w).status().code(), core::StatusCode::kAlreadyExists);
}

TEST(PhotoTexturesTest, ClearErrorsForMissingEmptyOrBrokenFolders) {
  World w;
  EXPECT_EQ(AddPhotoTextures("/nonexistent/photos", {}, &w).status().code(),
            core::StatusCode::kNotFound);
  const fs::path empty = ScratchDir("empty");
  EXPECT_EQ(AddPhotoTextures(empty, {}, &w).status().code(), core::StatusCode::kNotFound);
  const fs::path broken = ScratchDir("broken");
  std::ofstream(broken / "x.png") << "garbage";
  auto r = AddPhotoTextures(broken, {}, &w);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("x.png"), std::string::npos);
  EXPECT_TRUE(w.textures.empty());  // nothing half-added
}

TEST(PhotoTexturesTest, RealPhotoWallsGiveOrbFeatures) {
  const fs::path photos = kData / "tum_images";
  const std::string missing = exomap::testing::MissingData({photos});
  if (!missing.empty()) GTEST_SKIP() << missing << "; skipping the photo-wall check";
  World w = BoxRoom("");
  PhotoTextureOptions opt;
  opt.max_images = 4;
  auto ids = AddPhotoTextures(photos, opt, &w);
  ASSERT_TRUE(ids.ok()) << ids.status().ToString();
  ASSERT_EQ(ids->size(), 4u);
  ApplyPhotoTexturesToWalls(*ids, 1, &w);
  auto renderer = Renderer::Create(w);
  ASSERT_TRUE(renderer.ok()) << renderer.status().ToString();
  core::CameraCalibration cam;
  cam.width = 640;
  cam.height = 480;
  cam.fx = cam.fy = 500;
  cam.cx = 320;
  cam.cy = 240;
  // Camera at the room centre, 1.2 m high, looking along +x at the wall x = 4.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical z -> world x, optical x -> world -y
  T.translation() = Eigen::Vector3d(2, 2, 1.2);
  DepthNoiseOptions noise;
  noise.enabled = false;
  const RenderedView view = (*renderer)->Render(cam, T, noise, 1);
  cv::Mat grey;
  cv::cvtColor(view.color, grey, cv::COLOR_BGR2GRAY);
  std::vector<cv::KeyPoint> kps;
  cv::ORB::create(1000)->detect(grey, kps);
  EXPECT_GT(kps.size(), 300u) << "a photo-textured wall should look like a real scene to ORB";
}

}  // namespace
}  // namespace exomap::sim
