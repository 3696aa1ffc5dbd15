#pragma once
// Independent work items on a few threads, with results that do not depend on how many:
// each item writes only its own output slot, and the error returned is the one of the
// lowest failing item, as a sequential loop that stops at the first error would return.

#include <cstddef>
#include <functional>

#include "core/common/status.h"

namespace exomap::core {

// The threads `requested` workers means: itself when positive, every core otherwise.
int WorkerCount(int requested);

// Calls body(i) for every i in [0, n) on up to WorkerCount(workers) threads (the caller's
// own thread among them). Returns Ok, or the status of the lowest i whose body failed;
// items after a failure may or may not have run. body must be safe to call concurrently.
Status ParallelFor(size_t n, int workers, const std::function<Status(size_t)>& body);

}  // namespace exomap::core
