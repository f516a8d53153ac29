#pragma once
// Child processes for commands that fan work out (sweep, validate): each child is this same
// hapsim binary with other arguments, its output in a log file.

#include <sys/types.h>

#include <string>
#include <vector>

namespace hapsim::cli {

/// Path of the running hapsim executable.
std::string selfExe();

/// Starts args[0] with `args`; stdout and stderr go to `log` (truncated), stdin is /dev/null.
/// Throws std::runtime_error when it cannot start.
pid_t spawnLogged(const std::vector<std::string>& args, const std::string& log);

/// A waitpid() status as an exit code: the child's code, or 128 + the signal that ended it.
int exitCodeOf(int status);

}  // namespace hapsim::cli
