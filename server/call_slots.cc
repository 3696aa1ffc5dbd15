#include "server/call_slots.h"

#include <spdlog/spdlog.h>

#include <chrono>

namespace exomap::server {
namespace {

// A flood of refused calls logs one line per interval, not one per call.
constexpr int64_t kWarningIntervalSeconds = 10;

}  // namespace

CallSlots::Slot::~Slot() {
  if (owner_ != nullptr) owner_->in_use_.fetch_sub(1);
}

CallSlots::CallSlots(std::string what, std::string config_key, int limit)
    : what_(std::move(what)), config_key_(std::move(config_key)), limit_(limit) {}

std::optional<CallSlots::Slot> CallSlots::TryAcquire() {
  int taken = in_use_.load();
  while (taken < limit_) {
    if (in_use_.compare_exchange_weak(taken, taken + 1)) return Slot(this);
  }
  const int64_t refused = refused_.fetch_add(1) + 1;
  const int64_t now = std::chrono::duration_cast<std::chrono::seconds>(
                          std::chrono::steady_clock::now().time_since_epoch())
                          .count();
  int64_t last = last_warning_s_.load();
  if (now - last >= kWarningIntervalSeconds && last_warning_s_.compare_exchange_strong(last, now)) {
    spdlog::warn("{} refused so far: all {} {} slots were taken ({})", refused, limit_, what_,
                 config_key_);
  }
  return std::nullopt;
}

grpc::Status CallSlots::Refusal() const {
  return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                      "too many " + what_ + " at once: all " + std::to_string(limit_) +
                          " are in use (limit " + config_key_ +
                          " in the exomapd config); retry when one has finished");
}

}  // namespace exomap::server
