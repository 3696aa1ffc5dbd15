#include "server/map_view.h"

#include <utility>

namespace exomap::server {
namespace {

constexpr size_t kKeptEvents = 64;

}  // namespace

std::shared_ptr<const MapSnapshot> MapView::Current() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return current_;
}

void MapView::Publish(std::shared_ptr<const MapSnapshot> snapshot, MapEvent event) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (snapshot) current_ = std::move(snapshot);
    event.sequence = ++last_sequence_;
    events_.push_back(std::move(event));
    if (events_.size() > kKeptEvents) events_.erase(events_.begin());
  }
  changed_.notify_all();
}

std::optional<MapEvent> MapView::WaitForEvent(
    int64_t after_sequence, std::chrono::steady_clock::time_point deadline) const {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!changed_.wait_until(lock, deadline, [&] { return last_sequence_ > after_sequence; })) {
    return std::nullopt;
  }
  for (const MapEvent& e : events_) {
    if (e.sequence > after_sequence) return e;
  }
  return std::nullopt;  // unreachable: the newest event is always kept
}

int64_t MapView::LastSequence() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_sequence_;
}

}  // namespace exomap::server
