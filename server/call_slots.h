#pragma once
// Bounds on calls in flight at once (uploads, long-lived streams): a call beyond the bound
// is refused at once with RESOURCE_EXHAUSTED instead of taking a thread and memory.

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

namespace exomap::server {

class CallSlots {
 public:
  // Held by one call for as long as it runs; gives its slot back when destroyed, so a call
  // frees it on every way out (return, exception, cancellation).
  class Slot {
   public:
    explicit Slot(CallSlots* owner) : owner_(owner) {}
    Slot(Slot&& other) noexcept : owner_(other.owner_) { other.owner_ = nullptr; }
    Slot& operator=(Slot&&) = delete;
    Slot(const Slot&) = delete;
    ~Slot();

   private:
    CallSlots* owner_;
  };

  // At most `limit` calls at once. `what` names them in the refusal ("uploads"),
  // `config_key` is the key that sets `limit` ("calls.max_uploads").
  CallSlots(std::string what, std::string config_key, int limit);

  // A slot when fewer than the limit are taken; otherwise none (see Refusal()).
  std::optional<Slot> TryAcquire();

  // RESOURCE_EXHAUSTED saying that all slots are taken, the limit and the key that sets it.
  grpc::Status Refusal() const;

  int in_use() const { return in_use_.load(); }
  int limit() const { return limit_; }

 private:
  const std::string what_;
  const std::string config_key_;
  const int limit_;
  std::atomic<int> in_use_{0};
  std::atomic<int64_t> refused_{0};                           // calls refused since the start
  std::atomic<int64_t> last_warning_s_{-(int64_t{1} << 40)};  // steady clock, seconds
};

// Runs `fn` holding a slot of `slots` (no bound when null); its Refusal() when none is free.
template <typename Fn>
grpc::Status RunInSlot(CallSlots* slots, Fn&& fn) {
  if (slots == nullptr) return fn();
  std::optional<CallSlots::Slot> slot = slots->TryAcquire();
  if (!slot) return slots->Refusal();
  return fn();
}

}  // namespace exomap::server
