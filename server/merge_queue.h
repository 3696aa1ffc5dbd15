#pragma once
// The merge job queue: uploads are merged one at a time, in arrival order, on one worker
// thread, so RPC handlers never run long work. Progress is
// published on a board that WatchSession streams from.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "api/events.h"
#include "core/common/status.h"
#include "core/session/session.h"

namespace exomap::server {

using api::MergeProgress;  // what the board holds per session

// Latest progress per session; watchers wait for changes.
class ProgressBoard {
 public:
  // Records an event; wakes every watcher.
  void Publish(const MergeProgress& event);

  // The latest event of a session with its sequence number; false when none was published.
  bool Latest(const std::string& session_id, MergeProgress* event, int64_t* seq) const;

  // Waits until the session has an event newer than `after_seq` or `timeout` passes;
  // returns true with the event when there is one.
  bool WaitNewer(const std::string& session_id, int64_t after_seq,
                 std::chrono::milliseconds timeout, MergeProgress* event, int64_t* seq) const;

 private:
  struct Entry {
    int64_t seq = 0;
    MergeProgress event;
  };
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::string, Entry> entries_;
  int64_t next_seq_ = 1;
};

class MergeQueue {
 public:
  // Runs one merge; publishes progress on the board; must return (not throw) when
  // `cancelled` becomes true between stages, leaving the session to be merged again later.
  using Job = std::function<void(const std::string& session_id, ProgressBoard& board,
                                 const std::atomic<bool>& cancelled)>;

  // `on_idle`, when set, runs on the worker each time the queue runs empty after a merge
  // (exomapd drops what only merges need and returns freed memory to the system).
  explicit MergeQueue(Job job, std::function<void()> on_idle = nullptr);
  ~MergeQueue();

  // Queues a session behind those already waiting (a session already queued is not added
  // twice) and publishes it as "queued".
  void Enqueue(const std::string& session_id);

  // Runs `task` on the worker thread between two merges (before any queued merge) and
  // returns its status; the caller blocks until then. Rollback, remerge and retraining use
  // it so that they never overlap a merge. kUnavailable when the queue is stopping or
  // stopped; a task that throws returns kInternal.
  core::Status RunExclusive(std::function<core::Status()> task);

  // Stops the worker: the running job is asked to stop at its next stage boundary; queued
  // sessions stay unmerged in the store and are queued again at the next start.
  void Stop();

  // Number of sessions waiting or running.
  size_t pending() const;

  // True while the worker runs the merge of `session_id`.
  bool IsMerging(const std::string& session_id) const;

  // Blocks until no merge is queued or running and no administrative task is waiting or
  // running, or until the worker has stopped. Tests wait on it instead of sleeping.
  void WaitUntilIdle() const;

  // Blocks until at least `count` administrative tasks wait for the worker (their
  // RunExclusive callers are blocked), or until the worker has stopped. Lets a test order a
  // task against a merge it holds running.
  void WaitUntilTasksQueued(size_t count) const;

  ProgressBoard& board() { return board_; }

 private:
  struct ExclusiveTask;
  void Run();
  // Runs the queued exclusive tasks; called by the worker without holding mutex_.
  void RunExclusiveTasks(std::deque<std::shared_ptr<ExclusiveTask>> tasks);

  Job job_;
  std::function<void()> on_idle_;
  ProgressBoard board_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  mutable std::condition_variable state_changed_;  // for WaitUntilIdle, WaitUntilTasksQueued
  std::deque<std::string> queue_;
  std::deque<std::shared_ptr<ExclusiveTask>> exclusive_;  // run before the next merge
  std::string running_;
  bool tasks_running_ = false;
  bool worker_done_ = false;
  std::atomic<bool> stopping_{false};
  std::thread worker_;
};

}  // namespace exomap::server
