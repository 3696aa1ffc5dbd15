#pragma once
// The tests' scratch folders, under $TMPDIR (std::filesystem::temp_directory_path()):
// whatever a test writes goes under a TempDir, which removes it with everything in it when it
// goes out of scope (a failed ASSERT returns, so then too), or under a ScratchDir, which is
// removed when the test process exits.

#include <unistd.h>

#include <filesystem>
#include <random>
#include <string>
#include <system_error>

namespace exomap::testing {

// A fresh empty directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("exomap-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A fresh, empty folder `name` under one TempDir per process, which is removed with
// everything in it when the process exits normally (ctest runs one test per process).
inline std::filesystem::path ScratchDir(const std::string& name) {
  static const TempDir root;
  const std::filesystem::path dir = root.path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace exomap::testing
