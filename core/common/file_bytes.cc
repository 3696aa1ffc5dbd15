#include "core/common/file_bytes.h"

#include <fstream>
#include <sstream>

namespace exomap::core {

StatusOr<std::string> ReadFileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound(path.string() + ": cannot open");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) return DataLoss(path.string() + ": read error");
  return bytes.str();
}

}  // namespace exomap::core
