#include "core/process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

extern char** environ;

namespace hapsim {

pid_t spawnProcess(const std::vector<std::string>& argv, const ChildStreams& streams,
                   char* const* envp) {
  if (argv.empty()) {
    errno = EINVAL;
    return -1;
  }
  std::vector<std::string> copy = argv;
  std::vector<char*> args;
  for (auto& a : copy) args.push_back(a.data());
  args.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  constexpr int kWrite = O_WRONLY | O_CREAT | O_TRUNC;
  if (!streams.stdout_path.empty())
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, streams.stdout_path.c_str(), kWrite, 0644);
  if (streams.stderr_to_stdout)
    posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  else if (!streams.stderr_path.empty())
    posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, streams.stderr_path.c_str(), kWrite, 0644);
  if (!streams.stdin_path.empty())
    posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, streams.stdin_path.c_str(), O_RDONLY, 0);
  pid_t pid = 0;
  const int rc =
      posix_spawn(&pid, copy[0].c_str(), &fa, nullptr, args.data(), envp ? envp : environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    errno = rc;
    return -1;
  }
  return pid;
}

ExitStatus exitStatus(int status) {
  ExitStatus s;
  if (WIFEXITED(status)) {
    s.exited = true;
    s.code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    s.signal = WTERMSIG(status);
  }
  return s;
}

ExitStatus waitProcess(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return exitStatus(status);
}

}  // namespace hapsim
