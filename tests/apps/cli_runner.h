#pragma once
// Runs the hapsim binary (path compiled in as HAPSIM_BINARY) with arguments; captures exit code and
// output.

#include <string>

namespace hapsim::test {

struct CliResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

/// Runs `hapsim <args>` through /bin/sh; `args` is pasted verbatim (quote it yourself). `env`
/// ("VAR=value ...") goes before the command.
CliResult runHapsim(const std::string& args, const std::string& env = "");

/// Path of the source tree (compiled in as HAPSIM_SOURCE_DIR).
std::string sourceDir();

/// `name` in this process's scratch folder (created on first use, removed when the process
/// exits).
std::string scratch(const std::string& name);

}  // namespace hapsim::test
