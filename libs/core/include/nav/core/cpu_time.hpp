#pragma once
// CPU time of the calling thread: what one control cycle or one benchmarked call costs,
// whatever else the machine runs (a wall clock would count the other processes too).

#include <ctime>

namespace nav {

/// CPU time of the calling thread, ns (CLOCK_THREAD_CPUTIME_ID).
inline double thread_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e9 * static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec);
}

/// The same in ms.
inline double thread_cpu_ms() { return 1e-6 * thread_cpu_ns(); }

}  // namespace nav
