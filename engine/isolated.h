#pragma once
// Runs a piece of work in a child process with CPU-time and memory limits and brings back the
// bytes it produced. hapsim reads mesh files this way: assimp is a large parser of untrusted files,
// and a file that makes it loop, allocate without end or crash must end in one line and exit
// code 2, not take the run (or the machine's memory) with it. The child is a fork of the caller,
// so the work sees the caller's memory as it was; nothing the child changes comes back except
// the bytes.

#include <functional>
#include <stdexcept>
#include <string>

namespace hapsim::engine {

#if defined(__SANITIZE_ADDRESS__)
#define HAPSIM_ISOLATED_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HAPSIM_ISOLATED_ASAN 1
#endif
#endif
/// Whether IsolationLimits::memory_mb is enforced in this build: not under AddressSanitizer,
/// which maps terabytes up front, so no address-space limit leaves it room.
#ifdef HAPSIM_ISOLATED_ASAN
inline constexpr bool kMemoryLimitHolds = false;
#else
inline constexpr bool kMemoryLimitHolds = true;
#endif

struct IsolationLimits {
  double cpu_s = 120;       // CPU seconds the child may use
  double memory_mb = 2048;  // memory the child may add to what the caller had mapped (MB)
};

/// Why isolated work produced nothing; what() is one line for a user.
class IsolationFailure : public std::runtime_error {
 public:
  enum class Kind {
    kError,       // the work threw: what() is the exception's message
    kInputError,  // the work threw hapsim::InputError: what() is its message, unchanged
    kMemory,      // the work ran past limits.memory_mb
    kCpu,         // the work ran past limits.cpu_s
    kCrash,       // the child died (a signal, or an exit without an answer)
  };
  IsolationFailure(Kind k, const std::string& what) : std::runtime_error(what), kind(k) {}
  Kind kind;
};

/// Runs `work` in a child process within `limits` and returns the bytes it returned. Throws
/// IsolationFailure when it threw, ran past a limit or died. The memory limit holds where
/// kMemoryLimitHolds.
std::string runIsolated(const std::function<std::string()>& work, const IsolationLimits& limits);

}  // namespace hapsim::engine
