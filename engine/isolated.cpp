#include "engine/isolated.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <system_error>

#include "core/input_error.h"
#include "engine/text.h"

namespace hapsim::engine {
namespace {

// what the child writes first: how the work ended
constexpr char kOk = 'o', kThrew = 'e', kInputError = 'i', kOutOfMemory = 'm';

// bytes of address space this process has mapped now (/proc/self/statm, in pages)
double mappedBytes() {
  FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long pages = 0;
  const int n = std::fscanf(f, "%lu", &pages);
  std::fclose(f);
  return n == 1 ? static_cast<double>(pages) * static_cast<double>(sysconf(_SC_PAGESIZE)) : 0;
}

// set in the child when operator new found no memory: readers that catch std::bad_alloc and
// report a parse error (assimp does) still end as "out of memory"
bool g_out_of_memory = false;

double cpuSeconds(const rusage& u) {
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

bool writeAll(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

// the child: limits, the work, the answer, and _exit (no atexit handlers, no destructors of
// the parent's objects)
[[noreturn]] void child(int fd, const std::function<std::string()>& work,
                        const IsolationLimits& limits) {
  const auto cpu = static_cast<rlim_t>(std::ceil(limits.cpu_s));
  const rlimit cpu_limit{cpu, cpu + 1};  // SIGXCPU at the soft limit, SIGKILL a second later
  setrlimit(RLIMIT_CPU, &cpu_limit);
  if (kMemoryLimitHolds) {
    const auto as = static_cast<rlim_t>(mappedBytes() + limits.memory_mb * 1024.0 * 1024.0);
    const rlimit as_limit{as, as};
    setrlimit(RLIMIT_AS, &as_limit);
  }
  std::set_new_handler([] {
    g_out_of_memory = true;
    throw std::bad_alloc();
  });
  char tag = kOk;
  std::string body;
  try {
    body = work();
  } catch (const InputError& e) {
    tag = kInputError;
    body = e.what();
  } catch (const std::bad_alloc&) {
    tag = kOutOfMemory;
    body.clear();
  } catch (const std::exception& e) {
    tag = kThrew;
    body = e.what();
  } catch (...) {
    tag = kThrew;
    body = "an unknown exception";
  }
  if (g_out_of_memory) {
    tag = kOutOfMemory;
    body.clear();
  }
  const bool ok = writeAll(fd, &tag, 1) && writeAll(fd, body.data(), body.size());
  ::close(fd);
  _exit(ok ? 0 : 1);
}

std::string signalName(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  return abbrev ? std::string("SIG") + abbrev : "signal " + std::to_string(sig);
}

}  // namespace

std::string runIsolated(const std::function<std::string()>& work, const IsolationLimits& limits) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::system_error(errno, std::generic_category(), "pipe");
  std::fflush(nullptr);  // what the caller buffered is written once, not once per process
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::system_error(err, std::generic_category(), "fork");
  }
  if (pid == 0) {
    ::close(fds[0]);
    child(fds[1], work, limits);
  }
  ::close(fds[1]);
  std::string answer;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    answer.append(buf, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  rusage usage{};
  while (::wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }

  using Kind = IsolationFailure::Kind;
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    if (sig == SIGXCPU || (sig == SIGKILL && cpuSeconds(usage) >= limits.cpu_s))
      throw IsolationFailure(Kind::kCpu,
                             "ran past its limit of " + fmt(limits.cpu_s) + " s of CPU time");
    throw IsolationFailure(Kind::kCrash, "crashed (" + signalName(sig) + ")");
  }
  if (answer.empty() || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw IsolationFailure(Kind::kCrash, "died without an answer (exit status " +
                                             std::to_string(WEXITSTATUS(status)) + ")");
  const char tag = answer[0];
  answer.erase(0, 1);
  switch (tag) {
    case kOk:
      return answer;
    case kInputError:
      throw IsolationFailure(Kind::kInputError, answer);
    case kOutOfMemory:
      throw IsolationFailure(Kind::kMemory,
                             "needed more than its limit of " + fmt(limits.memory_mb) + " MB");
    default:
      throw IsolationFailure(Kind::kError, answer);
  }
}

}  // namespace hapsim::engine
