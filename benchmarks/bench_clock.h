// Wall and CPU clocks for the benchmarks: on a shared machine wall time includes waiting for
// the cores, so both are reported.
#pragma once

#include <time.h>

#include <chrono>

namespace pattern::bench {

inline double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// CPU seconds of this process so far (user + system).
inline double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace pattern::bench
