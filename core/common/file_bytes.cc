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

Status WriteFileWhole(const std::filesystem::path& file,
                      const std::function<Status(std::ostream&)>& write) {
  const std::filesystem::path partial = file.string() + ".partial";
  std::error_code ignored;
  Status written;
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) return InvalidArgument("cannot write " + partial.string());
    written = write(out);
    out.close();
    if (written.ok() && !out) {
      written = InvalidArgument("cannot write " + partial.string() + " (disk full?)");
    }
  }
  if (!written.ok()) {
    std::filesystem::remove(partial, ignored);
    return written;
  }
  std::error_code ec;
  std::filesystem::rename(partial, file, ec);
  if (ec) {
    std::filesystem::remove(partial, ignored);
    return InvalidArgument("cannot write " + file.string() + ": " + ec.message());
  }
  return Status::Ok();
}

}  // namespace exomap::core
