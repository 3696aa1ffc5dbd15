#include "tests/import/fixture_bags.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <mutex>

namespace exomap::import::testing {

namespace fs = std::filesystem;
namespace {

// Never destroyed, so that the exit handler can still use it.
const fs::path& ScratchRoot() {
  static const fs::path* root = [] {
    auto* r = new fs::path(fs::temp_directory_path() /
                           ("exomap_import_tests_" + std::to_string(::getpid())));
    fs::remove_all(*r);
    fs::create_directories(*r);
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(ScratchRoot(), ec);
    });
    return r;
  }();
  return *root;
}

}  // namespace

fs::path ScratchDir(const std::string& name) {
  const fs::path dir = ScratchRoot() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

fs::path FixtureBags(std::string* why) {
  static std::once_flag once;
  static fs::path dir;
  static std::string problem;
  std::call_once(once, [] {
    const fs::path fixtures = fs::path(EXOMAP_SOURCE_DIR) / "tests" / "import" / "fixtures";
    const fs::path images = RealData() / "euroc_images" / "loop_pairs" / "left_img_0.png";
    if (!fs::exists(images)) {
      problem = "real data missing: " + images.lexically_normal().string();
      return;
    }
    if (std::system("command -v node >/dev/null 2>&1") != 0) {
      problem = "node is not installed (apt-get install nodejs)";
      return;
    }
    if (!fs::exists(fixtures / "node_modules" / "@mcap" / "core")) {
      problem =
          "the fixture generator's npm packages are missing: npm ci --prefix " + fixtures.string();
      return;
    }
    // Under the scratch root, so that the bags (about 40 MB) go when the test process exits.
    const fs::path out = ScratchRoot() / "fixture_bags";
    fs::remove_all(out);
    const std::string command = "node '" + (fixtures / "make_bags.mjs").string() + "' '" +
                                RealData().string() + "' '" + out.string() + "' > '" +
                                (ScratchRoot() / "make_bags.log").string() + "' 2>&1";
    if (std::system(command.c_str()) != 0) {
      std::ifstream log(ScratchRoot() / "make_bags.log");
      problem = "make_bags.mjs failed: " + std::string(std::istreambuf_iterator<char>(log), {});
      return;
    }
    dir = out;
  });
  if (why) *why = problem;
  return dir;
}

}  // namespace exomap::import::testing
