#pragma once
// For tests that need the real data beside the checkout (../shared/data; DATA_TESTS in
// tests/CMakeLists.txt): the skip message names the path that is missing.

#include <filesystem>
#include <initializer_list>
#include <string>

namespace exomap::testing {

// "" when every path exists; else "real data missing: <the first one that does not>".
inline std::string MissingData(std::initializer_list<std::filesystem::path> paths) {
  for (const std::filesystem::path& p : paths) {
    if (!std::filesystem::exists(p)) return "real data missing: " + p.lexically_normal().string();
  }
  return "";
}

}  // namespace exomap::testing
