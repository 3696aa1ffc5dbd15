#include "bundle_parts.h"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace exomap::fuzz {
namespace {

// True for the names a bundle's reader looks at; nothing else is ever written to disk.
bool IsBundleFileName(std::string_view name) {
  for (std::string_view top : {"session.yaml", "graph.g2o", "labels.csv", "vertex_times.csv"}) {
    if (name == top) return true;
  }
  constexpr std::string_view kDir = "keyframes/";
  if (name.substr(0, kDir.size()) != kDir) return false;
  name.remove_prefix(kDir.size());
  const size_t slash = name.find('/');
  if (slash == 0 || slash == std::string_view::npos || slash > 6) return false;
  if (!std::all_of(name.begin(), name.begin() + slash, [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  const std::string_view file = name.substr(slash + 1);
  return file == "color.png" || file == "depth.png" || file == "right.png" || file == "cloud.ply";
}

}  // namespace

std::vector<std::pair<std::string, std::string>> SplitBundleParts(std::string_view input) {
  std::vector<std::pair<std::string, std::string>> parts;
  while (true) {
    const size_t end = input.find(kPartSeparator);
    std::string_view part = input.substr(0, end);
    const size_t newline = part.find('\n');
    if (newline != std::string_view::npos && IsBundleFileName(part.substr(0, newline))) {
      parts.emplace_back(std::string(part.substr(0, newline)), std::string(part.substr(newline + 1)));
    }
    if (end == std::string_view::npos) break;
    input.remove_prefix(end + kPartSeparator.size());
  }
  return parts;
}

std::string JoinBundleParts(const std::vector<std::pair<std::string, std::string>>& parts) {
  std::string out;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) out += kPartSeparator;
    out += parts[i].first + "\n" + parts[i].second;
  }
  return out;
}

std::string PackBundleDir(const std::filesystem::path& dir) {
  std::vector<std::pair<std::string, std::string>> parts;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    parts.emplace_back(std::filesystem::relative(entry.path(), dir).generic_string(), bytes.str());
  }
  std::sort(parts.begin(), parts.end());
  return JoinBundleParts(parts);
}

}  // namespace exomap::fuzz
