#pragma once
// Child processes for commands that fan work out (sweep, validate): each child is this same
// hapsim binary with other arguments, its output in a log file.

#include <sys/types.h>

#include <string>
#include <vector>

namespace hapsim::cli {

/// Path of the running hapsim executable.
std::string selfExe();

/// Starts args[0] with `args` (core/process.h); stdout and stderr go to `log` (truncated), stdin is
/// /dev/null.
/// The child gets HAPSIM_PARENT_PID, so it ends when this process does (endWithParent).
/// Throws std::runtime_error when it cannot start.
pid_t spawnLogged(const std::vector<std::string>& args, const std::string& log);

/// In a child spawnLogged started: asks the kernel to end this process when its parent goes, so
/// a killed sweep leaves no runs behind. Does nothing in a process started otherwise.
void endWithParent();

}  // namespace hapsim::cli
