#include "server/merge_queue.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <future>

namespace exomap::server {

void ProgressBoard::Publish(const MergeProgress& event) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    entries_[event.session_id] = Entry{next_seq_++, event};
  }
  changed_.notify_all();
}

bool ProgressBoard::Latest(const std::string& session_id, MergeProgress* event,
                           int64_t* seq) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = entries_.find(session_id);
  if (it == entries_.end()) return false;
  *event = it->second.event;
  *seq = it->second.seq;
  return true;
}

bool ProgressBoard::WaitNewer(const std::string& session_id, int64_t after_seq,
                              std::chrono::milliseconds timeout, MergeProgress* event,
                              int64_t* seq) const {
  std::unique_lock<std::mutex> lock(mutex_);
  auto newer = [&] {
    auto it = entries_.find(session_id);
    return it != entries_.end() && it->second.seq > after_seq;
  };
  if (!changed_.wait_for(lock, timeout, newer)) return false;
  const Entry& entry = entries_.at(session_id);
  *event = entry.event;
  *seq = entry.seq;
  return true;
}

struct MergeQueue::ExclusiveTask {
  std::function<core::Status()> run;
  std::promise<core::Status> done;
};

core::Status MergeQueue::RunExclusive(std::function<core::Status()> task) {
  auto entry = std::make_shared<ExclusiveTask>();
  entry->run = std::move(task);
  std::future<core::Status> result = entry->done.get_future();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return core::Status(core::StatusCode::kUnavailable, "exomapd is shutting down");
    exclusive_.push_back(entry);
  }
  wake_.notify_one();
  state_changed_.notify_all();
  return result.get();
}

void MergeQueue::RunExclusiveTasks(std::deque<std::shared_ptr<ExclusiveTask>> tasks) {
  for (const auto& task : tasks) {
    try {
      task->done.set_value(task->run());
    } catch (const std::exception& e) {
      spdlog::error("administrative task failed with an exception: {}", e.what());
      task->done.set_value(core::Internal(std::string("internal error: ") + e.what()));
    }
  }
}

MergeQueue::MergeQueue(Job job, std::function<void()> on_idle)
    : job_(std::move(job)), on_idle_(std::move(on_idle)), worker_([this] { Run(); }) {}

MergeQueue::~MergeQueue() { Stop(); }

void MergeQueue::Enqueue(const std::string& session_id) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (running_ == session_id ||
        std::find(queue_.begin(), queue_.end(), session_id) != queue_.end()) {
      return;
    }
    queue_.push_back(session_id);
  }
  MergeProgress queued;
  queued.session_id = session_id;
  board_.Publish(queued);
  wake_.notify_one();
}

void MergeQueue::Stop() {
  if (stopping_.exchange(true)) {
    if (worker_.joinable()) worker_.join();
    return;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

size_t MergeQueue::pending() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queue_.size() + (running_.empty() ? 0 : 1);
}

bool MergeQueue::IsMerging(const std::string& session_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return running_ == session_id;
}

void MergeQueue::WaitUntilIdle() const {
  std::unique_lock<std::mutex> lock(mutex_);
  state_changed_.wait(lock, [&] {
    return worker_done_ ||
           (queue_.empty() && running_.empty() && exclusive_.empty() && !tasks_running_);
  });
}

void MergeQueue::WaitUntilTasksQueued(size_t count) const {
  std::unique_lock<std::mutex> lock(mutex_);
  state_changed_.wait(lock, [&] { return worker_done_ || exclusive_.size() >= count; });
}

void MergeQueue::Run() {
  while (true) {
    std::string session_id;
    std::deque<std::shared_ptr<ExclusiveTask>> tasks;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty() || !exclusive_.empty(); });
      if (stopping_) {
        for (const auto& task : exclusive_) {
          task->done.set_value(
              core::Status(core::StatusCode::kUnavailable, "exomapd is shutting down"));
        }
        exclusive_.clear();
        worker_done_ = true;
        state_changed_.notify_all();
        return;
      }
      if (!exclusive_.empty()) {
        tasks.swap(exclusive_);
        tasks_running_ = true;
      } else {
        session_id = queue_.front();
        queue_.pop_front();
        running_ = session_id;
      }
    }
    if (!tasks.empty()) {
      RunExclusiveTasks(std::move(tasks));
      {
        std::lock_guard<std::mutex> lock(mutex_);
        tasks_running_ = false;
      }
      state_changed_.notify_all();
      continue;
    }
    try {
      job_(session_id, board_, stopping_);
    } catch (const std::exception& e) {
      // A bug in a stage must not take the daemon down; the session stays unmerged.
      spdlog::error("merge of session {} failed with an exception: {}", session_id, e.what());
      MergeProgress failed;
      failed.session_id = session_id;
      failed.stage = core::merge::MergeStage::kDone;
      failed.reason = std::string("internal error during merge: ") + e.what();
      failed.done = true;
      board_.Publish(failed);
    }
    bool idle = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      running_.clear();
      idle = queue_.empty() && exclusive_.empty();
    }
    state_changed_.notify_all();
    if (idle && on_idle_) on_idle_();
  }
}

}  // namespace exomap::server
