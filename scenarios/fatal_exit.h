#pragma once
// fatalInputError: ends the process at once for bad input that cannot be unwound, such as a
// script stuck in C code past its CPU-time limit. It prints one line on stderr, runs the
// cleanups registered with OnFatalExit (a half-written run folder is removed), and exits with
// code 2 without running destructors or atexit handlers.

#include <functional>
#include <string>

namespace hapsim {

[[noreturn]] void fatalInputError(const std::string& line);

/// While alive, fatalInputError calls `cleanup` first; cleanups run newest first.
class OnFatalExit {
 public:
  explicit OnFatalExit(std::function<void()> cleanup);
  ~OnFatalExit();
  OnFatalExit(const OnFatalExit&) = delete;
  OnFatalExit& operator=(const OnFatalExit&) = delete;

 private:
  int id_;
};

}  // namespace hapsim
