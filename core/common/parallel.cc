#include "core/common/parallel.h"

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace exomap::core {

int WorkerCount(int requested) {
  if (requested > 0) return requested;
  return std::max(1u, std::thread::hardware_concurrency());
}

Status ParallelFor(size_t n, int workers, const std::function<Status(size_t)>& body) {
  std::vector<Status> results(n);
  std::atomic<size_t> next{0};
  std::atomic<size_t> first_failure{n};  // items past it need not run
  auto work = [&] {
    for (size_t i = next++; i < n && i < first_failure; i = next++) {
      results[i] = body(i);
      if (!results[i].ok()) {
        size_t seen = first_failure.load();
        while (i < seen && !first_failure.compare_exchange_weak(seen, i)) {
        }
      }
    }
  };
  const size_t threads = std::min<size_t>(WorkerCount(workers), std::max<size_t>(n, 1));
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  const size_t failed = first_failure.load();
  return failed < n ? results[failed] : Status::Ok();
}

}  // namespace exomap::core
