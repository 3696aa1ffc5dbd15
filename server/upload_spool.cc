#include "server/upload_spool.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace exomap::server {
namespace {

std::string Errno() { return std::strerror(errno); }

// An anonymous read-write file in `directory`: O_TMPFILE where the filesystem has it, else
// a named one unlinked at once.
int OpenAnonymous(const std::string& directory) {
  int fd = ::open(directory.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd >= 0) return fd;
  std::string name = (std::filesystem::path(directory) / ".exomap-upload-XXXXXX").string();
  fd = ::mkostemp(name.data(), O_CLOEXEC);
  if (fd >= 0) ::unlink(name.c_str());
  return fd;
}

}  // namespace

std::string SpoolDirectoryOf(const std::string& store_path) {
  if (store_path.empty() || store_path == ":memory:") {
    return std::filesystem::temp_directory_path().string();
  }
  const std::filesystem::path parent = std::filesystem::path(store_path).parent_path();
  return parent.empty() ? "." : parent.string();
}

core::StatusOr<std::unique_ptr<UploadSpool>> UploadSpool::Create(const std::string& directory) {
  const int fd = OpenAnonymous(directory);
  if (fd < 0) {
    // The path is the operator's business: it goes to the log, not to the client.
    spdlog::error("cannot make an upload's temporary file in {}: {}", directory, Errno());
    return core::Status(core::StatusCode::kUnavailable,
                        "exomapd cannot take uploads now: it cannot make the upload's temporary "
                        "file (its log says why)");
  }
  return std::unique_ptr<UploadSpool>(new UploadSpool(fd, directory));
}

UploadSpool::~UploadSpool() { ::close(fd_); }

core::Status UploadSpool::Append(int64_t vertex_id, const std::string& bytes) {
  if (extents_.count(vertex_id)) {
    return core::InvalidArgument("keyframe for vertex " + std::to_string(vertex_id) +
                                 " spooled twice");
  }
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::pwrite(fd_, bytes.data() + written, bytes.size() - written,
                               static_cast<off_t>(end_ + written));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      // Out of disk space is the likely cause; the upload fails and stores nothing.
      spdlog::error("cannot write an upload's temporary file in {}: {}", directory_, Errno());
      return core::ResourceExhausted(
          "exomapd cannot keep this upload: writing its temporary file failed (the disk beside "
          "the store is full? its log says why)");
    }
    written += static_cast<size_t>(n);
  }
  extents_[vertex_id] = Extent{end_, static_cast<int64_t>(bytes.size())};
  end_ += static_cast<int64_t>(bytes.size());
  return core::Status::Ok();
}

core::StatusOr<std::string> UploadSpool::Read(int64_t vertex_id) const {
  auto it = extents_.find(vertex_id);
  if (it == extents_.end()) {
    return core::NotFound("no keyframe of vertex " + std::to_string(vertex_id) + " spooled");
  }
  std::string bytes(static_cast<size_t>(it->second.size), '\0');
  size_t read = 0;
  while (read < bytes.size()) {
    const ssize_t n = ::pread(fd_, bytes.data() + read, bytes.size() - read,
                              static_cast<off_t>(it->second.offset + read));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      spdlog::error("cannot read back an upload's temporary file in {}: {}", directory_,
                    n == 0 ? std::string("it is shorter than written") : Errno());
      return core::Internal(
          "exomapd could not read back the upload's temporary file (its log "
          "says why); nothing was stored, upload it again");
    }
    read += static_cast<size_t>(n);
  }
  return bytes;
}

}  // namespace exomap::server
