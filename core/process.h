#pragma once
// Child processes: start a program with its arguments and its standard streams redirected, wait
// for it. One posix_spawn wrapper for the CLI's workers, gnuplot and ffmpeg.

#include <sys/types.h>

#include <string>
#include <vector>

namespace hapsim {

/// Where a child's standard streams go; an empty path leaves the stream as this process's.
struct ChildStreams {
  std::string stdin_path;         ///< opened read-only ("/dev/null" for no input)
  std::string stdout_path;        ///< created or truncated ("/dev/null" to drop)
  std::string stderr_path;        ///< likewise
  bool stderr_to_stdout = false;  ///< stderr goes where stdout goes (stderr_path unused)
};

/// Starts argv[0] (a path: PATH is not searched) with `argv`, `streams` and `envp` (a
/// null-terminated environment; nullptr: this process's). Returns the child's pid, or -1 with
/// errno set to why it could not start.
pid_t spawnProcess(const std::vector<std::string>& argv, const ChildStreams& streams = {},
                   char* const* envp = nullptr);

/// How a child ended, from a waitpid() status.
struct ExitStatus {
  bool exited = false;  ///< by exit(), else by a signal
  int code = -1;        ///< the exit code when it exited, else -1
  int signal = 0;       ///< the signal that ended it otherwise
  bool success() const { return exited && code == 0; }
  /// As the shell's $?: the exit code, or 128 + the signal.
  int shellCode() const { return exited ? code : 128 + signal; }
};
ExitStatus exitStatus(int waitpid_status);

/// Waits for `pid` to end (retrying when a signal interrupts the wait).
ExitStatus waitProcess(pid_t pid);

}  // namespace hapsim
