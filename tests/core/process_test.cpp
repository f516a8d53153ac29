#include "core/process.h"

#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Process, RedirectsWaitsAndReportsTheExitCode) {
  const std::string dir = testing::TempDir() + "core_process";
  std::filesystem::create_directories(dir);
  hapsim::ChildStreams both;
  both.stdin_path = "/dev/null";
  both.stdout_path = dir + "/both.log";
  both.stderr_to_stdout = true;
  pid_t pid = hapsim::spawnProcess({"/bin/sh", "-c", "echo out; echo err >&2; exit 3"}, both);
  ASSERT_GT(pid, 0);
  hapsim::ExitStatus st = hapsim::waitProcess(pid);
  EXPECT_TRUE(st.exited);
  EXPECT_EQ(st.code, 3);
  EXPECT_FALSE(st.success());
  EXPECT_EQ(slurp(both.stdout_path), "out\nerr\n");

  hapsim::ChildStreams apart;
  apart.stdout_path = "/dev/null";
  apart.stderr_path = dir + "/err.log";
  pid = hapsim::spawnProcess({"/bin/sh", "-c", "echo out; echo err >&2"}, apart);
  ASSERT_GT(pid, 0);
  EXPECT_TRUE(hapsim::waitProcess(pid).success());
  EXPECT_EQ(slurp(apart.stderr_path), "err\n");

  pid = hapsim::spawnProcess({"/bin/sh", "-c", "kill -9 $$"});
  ASSERT_GT(pid, 0);
  st = hapsim::waitProcess(pid);
  EXPECT_FALSE(st.exited);
  EXPECT_EQ(st.code, -1);
  EXPECT_EQ(st.shellCode(), 128 + 9);
}

TEST(Process, AMissingProgramSetsErrno) {
  errno = 0;
  EXPECT_EQ(hapsim::spawnProcess({"/nonexistent/program"}), -1);
  EXPECT_EQ(errno, ENOENT);
}

}  // namespace
