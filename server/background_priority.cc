#include "server/background_priority.h"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace exomap::server {

void RunThisThreadInTheBackground(int nice) {
  if (nice <= 0) return;
  errno = 0;
  int process_nice = getpriority(PRIO_PROCESS, static_cast<id_t>(getpid()));
  if (process_nice == -1 && errno != 0) process_nice = 0;  // unreadable: count from 0
  const int wanted = std::min(19, process_nice + nice);
  const auto thread_id = static_cast<id_t>(syscall(SYS_gettid));
  if (setpriority(PRIO_PROCESS, thread_id, wanted) != 0) {
    spdlog::warn("could not lower the priority of background work to nice {}: {}", wanted,
                 std::strerror(errno));
  }
}

}  // namespace exomap::server
