#pragma once
// Keyframe features extracted while an upload is still streaming in: each validated keyframe's
// colour image is handed to a few threads, so that by the time the upload is stored its ORB
// and SIFT features are ready to store beside it and the merge only adds BoW vectors. Core
// decides what the features are (merge::ExtractFeatureBlobs); this only schedules them.

#include <condition_variable>
#include <deque>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/merge/keyframe_features.h"

namespace exomap::server {

class FeaturePool {
 public:
  using Result = core::StatusOr<core::merge::KeyframeFeatureBlobs>;

  // Starts `threads` threads (0: one per core) that extract with `options`, at `nice`
  // below the process's priority (RunThisThreadInTheBackground).
  FeaturePool(int threads, core::merge::FeatureOptions options, int nice = 0);
  // Drops work not yet started (its futures report broken_promise) and joins the threads.
  ~FeaturePool();
  FeaturePool(const FeaturePool&) = delete;
  FeaturePool& operator=(const FeaturePool&) = delete;

  // Queues the extraction of one colour image (PNG or JPEG bytes); errors start with `what`.
  std::future<Result> Extract(std::string what, std::shared_ptr<const std::string> color_image);

 private:
  void Work();

  const core::merge::FeatureOptions options_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::packaged_task<Result()>> queue_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace exomap::server
