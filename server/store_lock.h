#pragma once
// One exomapd per store file: an exclusive flock(2) on "<store>.lock" beside it.

#include <memory>
#include <string>

#include "core/common/status.h"

namespace exomap::server {

class StoreLock {
 public:
  // Takes the lock of the store at `store_path` and writes this process's pid into the lock
  // file. kFailedPrecondition "store X is in use by another exomapd (pid N)" while another
  // process holds it. The kernel releases the lock when the holder exits, however it exits:
  // a SIGKILLed exomapd never blocks the next start, and the file left behind means nothing.
  static core::StatusOr<std::unique_ptr<StoreLock>> Acquire(const std::string& store_path);

  // The lock file's path for a store: "<store>.lock".
  static std::string PathFor(const std::string& store_path) { return store_path + ".lock"; }

  // Releases the lock (the file stays).
  ~StoreLock();

  StoreLock(const StoreLock&) = delete;
  StoreLock& operator=(const StoreLock&) = delete;

 private:
  explicit StoreLock(int fd) : fd_(fd) {}
  int fd_;
};

}  // namespace exomap::server
