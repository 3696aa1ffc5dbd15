#include "server/feature_pool.h"

#include <algorithm>

#include "server/background_priority.h"

namespace exomap::server {

FeaturePool::FeaturePool(int threads, core::merge::FeatureOptions options, int nice)
    : options_(std::move(options)) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 0; i < threads; ++i) {
    threads_.emplace_back([this, nice] {
      RunThisThreadInTheBackground(nice);
      Work();
    });
  }
}

FeaturePool::~FeaturePool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
}

std::future<FeaturePool::Result> FeaturePool::Extract(
    std::string what, std::shared_ptr<const std::string> color_image) {
  std::packaged_task<Result()> task([this, what = std::move(what), color = std::move(color_image)] {
    return core::merge::ExtractFeatureBlobs(*color, options_, what);
  });
  std::future<Result> result = task.get_future();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(std::move(task));
  }
  wake_.notify_one();
  return result;
}

void FeaturePool::Work() {
  while (true) {
    std::packaged_task<Result()> task;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      task = std::move(queue_.front());
      queue_.pop_front();
    }
    task();  // an exception, if any, is handed to the future
  }
}

}  // namespace exomap::server
