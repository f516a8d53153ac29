#include "apps/hapsim/process.h"

#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "apps/hapsim/commands.h"
#include "core/process.h"

extern char** environ;

namespace hapsim::cli {

std::string selfExe() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

namespace {
constexpr const char* kParentPid = "HAPSIM_PARENT_PID";
}  // namespace

pid_t spawnLogged(const std::vector<std::string>& args, const std::string& log) {
  // this environment with HAPSIM_PARENT_PID=<this pid>
  const std::string prefix = std::string(kParentPid) + "=";
  std::string parent = prefix + std::to_string(::getpid());
  std::vector<char*> env;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, prefix.c_str(), prefix.size()) != 0) env.push_back(*e);
  env.push_back(parent.data());
  env.push_back(nullptr);
  ChildStreams streams;
  streams.stdin_path = "/dev/null";
  streams.stdout_path = log;
  streams.stderr_to_stdout = true;
  const pid_t pid = spawnProcess(args, streams, env.data());
  if (pid < 0) throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(errno));
  return pid;
}

void endWithParent() {
  const char* text = std::getenv(kParentPid);
  if (!text) return;
  const long parent = std::strtol(text, nullptr, 10);
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) _exit(kExitInternal);  // the parent went before the request took
}

}  // namespace hapsim::cli
