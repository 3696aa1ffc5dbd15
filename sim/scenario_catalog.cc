#include "sim/scenario_catalog.h"

#include <algorithm>
#include <system_error>

namespace exomap::sim {
namespace fs = std::filesystem;

std::vector<fs::path> DefaultScenarioDirs(const fs::path& executable) {
  const fs::path bin = executable.parent_path();
  return {bin / "scenarios", (bin / ".." / "share" / "exomap" / "scenarios").lexically_normal()};
}

core::StatusOr<fs::path> FindScenarioDir(const std::string& flag_value, const fs::path& executable) {
  std::error_code ec;
  if (!flag_value.empty()) {
    if (fs::is_directory(flag_value, ec)) return fs::path(flag_value);
    return core::NotFound("--scenarios " + flag_value + ": no such folder");
  }
  std::string looked;
  for (const fs::path& dir : DefaultScenarioDirs(executable)) {
    if (fs::is_directory(dir, ec)) return dir;
    looked += (looked.empty() ? "" : " or ") + dir.string();
  }
  return core::NotFound("no scenarios folder in " + looked +
                        "; pass the folder holding the scenario folders as --scenarios DIR");
}

std::vector<std::string> ListScenarios(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& folder = it->path();
    if (fs::exists(folder / "scenario.yaml", ec) || fs::exists(folder / "euroc.yaml", ec)) {
      names.push_back(folder.filename().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

fs::path ExecutablePath(const char* argv0) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) return self;
  return fs::absolute(argv0, ec);
}

}  // namespace exomap::sim
