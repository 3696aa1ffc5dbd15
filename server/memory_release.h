#pragma once
// Returning freed memory to the system once the daemon has nothing left to do.

namespace exomap::server {

// Hands every freed page the allocator still holds back to the system: jemalloc's arenas
// are purged when exomapd runs on jemalloc (the daemon links it), glibc's heap is trimmed
// otherwise. The allocator keeps freed pages for a while so that busy work (SIFT's image
// pyramids, octree nodes) reuses them instead of faulting fresh ones; exomapd calls this
// whenever its merge queue runs empty, so the idle daemon holds only what it uses.
void ReleaseFreedMemory();

}  // namespace exomap::server
