#include "tests/apps/cli_runner.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hapsim::test {

std::string sourceDir() { return HAPSIM_SOURCE_DIR; }

std::string scratch(const std::string& name) {
  struct Dir {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("hapsim_cli_" + std::to_string(::getpid()));
    Dir() { std::filesystem::create_directories(path); }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return (dir.path / name).string();
}

CliResult runHapsim(const std::string& args, const std::string& env) {
  namespace fs = std::filesystem;
  static int counter = 0;
  const fs::path dir = fs::temp_directory_path();
  const std::string stem =
      "hapsim_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const fs::path out = dir / (stem + ".out"), err = dir / (stem + ".err");
  std::string cmd = env;  // built by appends: gcc 12 warns falsely on "lit" + std::string&&
  cmd += " '";
  cmd += HAPSIM_BINARY;
  cmd += "' " + args;
  cmd += " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  auto slurp = [](const fs::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

}  // namespace hapsim::test
