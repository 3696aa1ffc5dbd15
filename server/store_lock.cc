#include "server/store_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace exomap::server {
namespace {

// The pid the holder wrote into the lock file, as text; "?" when there is none.
std::string HolderPid(int fd) {
  char buf[32] = {};
  const ssize_t n = pread(fd, buf, sizeof(buf) - 1, 0);
  std::string pid(buf, n > 0 ? static_cast<size_t>(n) : 0);
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid.empty() ? "?" : pid;
}

// Replaces the lock file's content with this process's pid (for the message a second
// exomapd prints); a failure here does not weaken the lock itself.
void WritePid(int fd) {
  const std::string pid = std::to_string(getpid()) + "\n";
  if (ftruncate(fd, 0) == 0) {
    [[maybe_unused]] ssize_t written = pwrite(fd, pid.data(), pid.size(), 0);
  }
}

}  // namespace

core::StatusOr<std::unique_ptr<StoreLock>> StoreLock::Acquire(const std::string& store_path) {
  // The canonical path, so that every name of the same file (relative, through a symlink)
  // finds the same lock.
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(store_path, ec);
  const std::string path = PathFor(ec ? store_path : canonical.string());
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    return core::FailedPrecondition("cannot open the lock file " + path + " of store " +
                                    store_path + ": " + std::strerror(errno));
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const std::string pid = HolderPid(fd);
    close(fd);
    if (error == EWOULDBLOCK) {
      return core::FailedPrecondition("store " + store_path + " is in use by another exomapd (pid " +
                                      pid + "; lock file " + path + ")");
    }
    return core::FailedPrecondition("cannot lock " + path + " of store " + store_path + ": " +
                                    std::strerror(error));
  }
  WritePid(fd);
  return std::unique_ptr<StoreLock>(new StoreLock(fd));
}

StoreLock::~StoreLock() { close(fd_); }

}  // namespace exomap::server
