#include "apps/hapsim/process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "apps/hapsim/commands.h"

extern char** environ;

namespace hapsim::cli {

std::string selfExe() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

namespace {
constexpr const char* kParentPid = "HAPSIM_PARENT_PID";
}  // namespace

pid_t spawnLogged(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  // this environment with HAPSIM_PARENT_PID=<this pid>
  const std::string prefix = std::string(kParentPid) + "=";
  std::string parent = prefix + std::to_string(::getpid());
  std::vector<char*> env;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, prefix.c_str(), prefix.size()) != 0) env.push_back(*e);
  env.push_back(parent.data());
  env.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, copy[0].c_str(), &fa, nullptr, argv.data(), env.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + copy[0] + ": " + std::strerror(rc));
  return pid;
}

void endWithParent() {
  const char* text = std::getenv(kParentPid);
  if (!text) return;
  const long parent = std::strtol(text, nullptr, 10);
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) _exit(kExitInternal);  // the parent went before the request took
}

int exitCodeOf(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace hapsim::cli
