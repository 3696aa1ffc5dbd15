#pragma once
// Background work (merges, administrative tasks, feature extraction of uploads) runs at a
// lower CPU priority than the calls a controller waits for (Localize, TrackSession,
// PlanPath), so that on a small machine a merge takes the cores only when no query needs
// them. Linux gives each thread its own nice value, and threads a thread starts inherit it.

namespace exomap::server {

// Sets the calling thread's nice value to the process's own plus `nice` (capped at 19);
// calling it again with the same value changes nothing. A failure is logged, not fatal:
// the work then runs at the process's priority.
void RunThisThreadInTheBackground(int nice);

}  // namespace exomap::server
