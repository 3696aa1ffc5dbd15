#include "server/idle_watchdog.h"

#include <grpc/grpc.h>
#include <spdlog/spdlog.h>

namespace exomap::server {

IdleWatchdog::IdleWatchdog(Clock::duration idle, grpc::StatusCode code, std::string message)
    : idle_(idle), code_(code), message_(std::move(message)), thread_([this] { Run(); }) {}

IdleWatchdog::~IdleWatchdog() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void IdleWatchdog::Run() {
  std::unique_lock<std::mutex> lock(mu_);
  while (!stopping_) {
    const std::optional<Clock::time_point> next = CancelDue(Clock::now());
    if (next) {
      wake_.wait_until(lock, *next);
    } else {
      wake_.wait(lock);
    }
  }
}

std::optional<IdleWatchdog::Clock::time_point> IdleWatchdog::CancelDue(Clock::time_point now) {
  std::optional<Clock::time_point> next;
  for (Watch* watch : watches_) {
    if (!watch->waiting_since_ || watch->timed_out_) continue;
    const Clock::time_point due = *watch->waiting_since_ + idle_;
    if (due > now) {
      if (!next || due < *next) next = due;
      continue;
    }
    // The call is alive: its Watch is registered, and unregistering takes mu_. gRPC sends
    // this status and message to the client and ends the handler's blocked read.
    grpc_call_cancel_with_status(watch->rpc_->c_call(), static_cast<grpc_status_code>(code_),
                                 message_.c_str(), nullptr);
    watch->timed_out_ = true;
    spdlog::warn("{}: {}", watch->rpc_->peer(), message_);
  }
  return next;
}

IdleWatchdog::Watch::Watch(IdleWatchdog* dog, grpc::ServerContext* rpc) : dog_(dog), rpc_(rpc) {
  if (dog_ == nullptr) return;
  std::lock_guard<std::mutex> lock(dog_->mu_);
  dog_->watches_.insert(this);
}

IdleWatchdog::Watch::~Watch() {
  if (dog_ == nullptr) return;
  EndWait();
  std::lock_guard<std::mutex> lock(dog_->mu_);
  dog_->watches_.erase(this);
}

void IdleWatchdog::Watch::BeginWait() {
  if (dog_ == nullptr) return;
  {
    std::lock_guard<std::mutex> lock(dog_->mu_);
    waiting_since_ = Clock::now();
  }
  // The watchdog may be asleep with no deadline to wake for (one wake-up per message).
  dog_->wake_.notify_one();
}

void IdleWatchdog::Watch::EndWait() {
  if (dog_ == nullptr) return;
  std::lock_guard<std::mutex> lock(dog_->mu_);
  waiting_since_.reset();
}

bool IdleWatchdog::Watch::timed_out() const {
  if (dog_ == nullptr) return false;
  std::lock_guard<std::mutex> lock(dog_->mu_);
  return timed_out_;
}

}  // namespace exomap::server
