#pragma once
// Placing a run's threads on fixed CPUs (bench render --pin-threads), so that a share of wall time
// measures the work and not where the kernel put the threads: some kernels (this project's VMs)
// now and then run two busy threads on one CPU while the other idles, which moves a run's wall
// time as much as the share itself.

#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

namespace hapsim::bench {

/// The CPUs this process may run on, in order; empty if unknown.
inline std::vector<int> allowedCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

/// Thread `tid` on the CPUs `cpus` only.
inline bool setThreadCpus(pid_t tid, const std::vector<int>& cpus) {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int c : cpus) CPU_SET(c, &set);
  return sched_setaffinity(tid, sizeof set, &set) == 0;
}

/// The calling thread's id.
inline pid_t callingThread() { return static_cast<pid_t>(::syscall(SYS_gettid)); }

/// The calling thread (a run's simulation) on cpus[0] and every other thread of the process
/// (sensing and planning, frames, Mesa's) on cpus[1]. False (nothing changed) with fewer than two
/// CPUs, or when a thread could not be placed.
inline bool pinRunThreads(const std::vector<int>& cpus) {
  if (cpus.size() < 2) return false;
  const pid_t self = callingThread();
  bool ok = true;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    const auto tid = static_cast<pid_t>(std::stol(task.path().filename().string()));
    ok = setThreadCpus(tid, {tid == self ? cpus[0] : cpus[1]}) && ok;
  }
  return ok;
}

}  // namespace hapsim::bench
