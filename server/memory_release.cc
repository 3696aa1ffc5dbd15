#include "server/memory_release.h"

#include <malloc.h>

#include <cstddef>
#include <string>

// jemalloc's control interface, present only when the program links jemalloc (exomapd
// does; the test binaries run on glibc's malloc). Weak, so that it is null otherwise.
extern "C" int mallctl(const char* name, void* oldp, size_t* oldlenp, void* newp, size_t newlen)
    __attribute__((weak));

namespace exomap::server {

void ReleaseFreedMemory() {
  if (mallctl != nullptr) {
    constexpr unsigned kAllArenas = 4096;  // jemalloc's MALLCTL_ARENAS_ALL
    const std::string purge = "arena." + std::to_string(kAllArenas) + ".purge";
    mallctl(purge.c_str(), nullptr, nullptr, nullptr, 0);
    return;
  }
  malloc_trim(0);
}

}  // namespace exomap::server
