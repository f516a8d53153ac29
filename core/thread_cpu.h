#pragma once
// The calling thread's CPU time, the clock the run's profile and the benchmarks time work with: on
// a shared machine it leaves out the time other processes held the core. A measurement only;
// nothing a run decides may read it.

#include <ctime>

namespace hapsim {

/// CPU time the calling thread has used (ms), CLOCK_THREAD_CPUTIME_ID.
inline double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

}  // namespace hapsim
