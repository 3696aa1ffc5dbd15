#include "sim/textures_photo.h"

#include <algorithm>
#include <cctype>
#include <opencv2/imgcodecs.hpp>
#include <set>

namespace exomap::sim {
namespace {

namespace fs = std::filesystem;

bool IsImageFile(const fs::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

// Decodes the image header and pixels; returns an error naming the file when it cannot.
core::Status CheckImage(const fs::path& p, int min_side) {
  cv::Mat img;
  try {
    img = cv::imread(p.string(), cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return core::InvalidArgument("photo texture " + p.string() + ": " + e.what());
  }
  if (img.empty()) return core::InvalidArgument("photo texture " + p.string() + " cannot be decoded");
  if (std::min(img.cols, img.rows) < min_side) {
    return core::InvalidArgument("photo texture " + p.string() + " is smaller than " +
                                 std::to_string(min_side) + " px");
  }
  return core::Status::Ok();
}

}  // namespace

core::StatusOr<std::vector<std::string>> AddPhotoTextures(const fs::path& folder,
                                                          const PhotoTextureOptions& o,
                                                          World* world) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    return core::NotFound("photo texture folder " + folder.string() + " does not exist");
  }
  if (!(o.tile_size_m > 0)) return core::InvalidArgument("photo tile_size_m must be > 0");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (entry.is_regular_file() && IsImageFile(entry.path())) files.push_back(entry.path());
  }
  if (ec) return core::FailedPrecondition("cannot list " + folder.string() + ": " + ec.message());
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    return core::NotFound("no .png/.jpg images in photo texture folder " + folder.string());
  }
  if (o.max_images > 0 && static_cast<int>(files.size()) > o.max_images) files.resize(o.max_images);
  std::set<std::string> taken;
  for (const Texture& t : world->textures) taken.insert(t.id);
  std::vector<Texture> added;
  std::vector<std::string> ids;
  for (const fs::path& f : files) {
    EXOMAP_RETURN_IF_ERROR(CheckImage(f, o.min_side_px));
    Texture t;
    t.id = o.id_prefix + f.stem().string();
    if (!taken.insert(t.id).second) {
      return core::AlreadyExists("texture id '" + t.id + "' (from " + f.string() +
                                 ") is already in the world");
    }
    t.type = "photo";
    t.image = fs::absolute(f).lexically_normal().string();
    t.tile_size_m = o.tile_size_m;
    added.push_back(t);
    ids.push_back(t.id);
  }
  world->textures.insert(world->textures.end(), added.begin(), added.end());
  return ids;
}

int ApplyPhotoTexturesToWalls(const std::vector<std::string>& texture_ids, int every_nth,
                              World* world) {
  if (texture_ids.empty() || every_nth <= 0) return 0;
  int changed = 0;
  for (size_t i = 0; i < world->walls.size(); i += every_nth) {
    world->walls[i].texture = texture_ids[changed % texture_ids.size()];
    ++changed;
  }
  return changed;
}

}  // namespace exomap::sim
