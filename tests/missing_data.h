#pragma once
// For tests that need the real data (DATA_TESTS in tests/CMakeLists.txt): RealData() is the
// real-data folder, the CMake cache variable EXOMAP_DATA_DIR (docs/benchmarks.md, "Real
// data"); MissingData() gives the skip message naming the path that is missing.

#include <filesystem>
#include <initializer_list>
#include <string>

namespace exomap::testing {

// The real-data folder the build was configured with (absolute; it may not exist).
inline std::filesystem::path RealData() { return std::filesystem::path(EXOMAP_DATA_DIR); }

// "" when every path exists; else "real data missing: <the first one that does not> (...)",
// the parenthesis saying where the real-data folder is configured.
inline std::string MissingData(std::initializer_list<std::filesystem::path> paths) {
  for (const std::filesystem::path& p : paths) {
    if (!std::filesystem::exists(p)) {
      return "real data missing: " + p.lexically_normal().string() +
             " (the real-data folder, EXOMAP_DATA_DIR, see docs/benchmarks.md)";
    }
  }
  return "";
}

}  // namespace exomap::testing
