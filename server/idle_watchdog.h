#pragma once
// One thread that ends the calls whose client has sent nothing for too long. gRPC's sync
// reads block, so a call cannot time out its own read: it registers a Watch, marks when it
// starts and stops waiting for the client, and the watchdog cancels a call that waited
// longer than the bound, with a status (code and message) the client receives.

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <unordered_set>

namespace exomap::server {

class IdleWatchdog {
 public:
  using Clock = std::chrono::steady_clock;

  // A call waiting for its client longer than `idle` is cancelled with `code` and `message`.
  IdleWatchdog(Clock::duration idle, grpc::StatusCode code, std::string message);
  // Stops the thread. Every Watch must have been destroyed.
  ~IdleWatchdog();
  IdleWatchdog(const IdleWatchdog&) = delete;
  IdleWatchdog& operator=(const IdleWatchdog&) = delete;

  // One call under watch, for its handler's lifetime; not waiting until BeginWait().
  class Watch {
   public:
    // `dog` null: nothing is watched (timed_out() stays false).
    Watch(IdleWatchdog* dog, grpc::ServerContext* rpc);
    ~Watch();
    Watch(const Watch&) = delete;
    Watch& operator=(const Watch&) = delete;

    // The handler is about to block reading the client's next message.
    void BeginWait();
    // The read returned (a message, the end of the stream, or the cancellation).
    void EndWait();
    // True once the watchdog has cancelled this call for being idle.
    bool timed_out() const;

   private:
    friend class IdleWatchdog;
    IdleWatchdog* dog_;
    grpc::ServerContext* rpc_;
    std::optional<Clock::time_point> waiting_since_;  // guarded by dog_->mu_
    bool timed_out_ = false;                          // guarded by dog_->mu_
  };

  // The status idle calls are cancelled with, for the handler to return (and log).
  grpc::Status status() const { return grpc::Status(code_, message_); }

 private:
  void Run();
  // Cancels the waiting calls that are due; the earliest deadline still to come, if any.
  std::optional<Clock::time_point> CancelDue(Clock::time_point now);

  const Clock::duration idle_;
  const grpc::StatusCode code_;
  const std::string message_;
  mutable std::mutex mu_;
  std::condition_variable wake_;
  std::unordered_set<Watch*> watches_;  // guarded by mu_
  bool stopping_ = false;               // guarded by mu_
  std::thread thread_;                  // last: starts after the members above exist
};

}  // namespace exomap::server
