#pragma once
// The keyframes of one upload, kept on disk until the upload is stored, so that the daemon
// holds one keyframe of an upload at a time, not the whole session.

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "core/common/status.h"

namespace exomap::server {

class UploadSpool {
 public:
  // An empty spool: an anonymous file in `directory` (the store's, so that it is on the
  // store's disk), removed from the directory at once, so that nothing of it is left behind
  // when the upload ends, fails or the daemon dies. UNAVAILABLE when no file can be made
  // there (the log names the directory and the reason; the client is not told the path).
  static core::StatusOr<std::unique_ptr<UploadSpool>> Create(const std::string& directory);
  ~UploadSpool();  // closes the file; its space goes back to the disk
  UploadSpool(const UploadSpool&) = delete;
  UploadSpool& operator=(const UploadSpool&) = delete;

  // Writes the bytes of vertex `vertex_id`'s keyframe (one per vertex); RESOURCE_EXHAUSTED
  // when the file cannot take them (a full disk).
  core::Status Append(int64_t vertex_id, const std::string& bytes);

  // The bytes appended for `vertex_id`; kNotFound when none were.
  core::StatusOr<std::string> Read(int64_t vertex_id) const;

  // Where each vertex's keyframe is, in ascending vertex id order.
  struct Extent {
    int64_t offset = 0;
    int64_t size = 0;
  };
  const std::map<int64_t, Extent>& keyframes() const { return extents_; }

 private:
  UploadSpool(int fd, std::string directory) : fd_(fd), directory_(std::move(directory)) {}

  int fd_;
  std::string directory_;  // for messages
  int64_t end_ = 0;
  std::map<int64_t, Extent> extents_;
};

// The directory uploads spool in: the store's (the working directory for a bare file
// name), or the system's temporary directory for an in-memory store.
std::string SpoolDirectoryOf(const std::string& store_path);

}  // namespace exomap::server
