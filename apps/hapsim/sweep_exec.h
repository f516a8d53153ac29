#pragma once
// The part of `hapsim sweep` that `hapsim benchmark` shares: run a list of runs as separate
// `hapsim run` processes, a few at a time, resumable, and collect results.jsonl, results.csv and
// summary.json.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "scenarios/sweep.h"

namespace hapsim::cli {

struct SweepExecOptions {
  std::filesystem::path out;  // the sweep folder
  int jobs = 0;               // 0 = the number of cores
  std::string shard = "1/1";  // I/N
  bool render = false;
  bool force = false;
  const char* what = "sweep";  // names the command in messages
};

/// Declares the options every batch command (sweep, benchmark) has on `cmd`: --jobs, --shard,
/// --render, --force, into o.jobs, o.shard, o.render and o.force.
template <class Options>
void addBatchOptions(CLI::App* cmd, Options& o) {
  cmd->add_option("--jobs", o.jobs, "Runs at a time (default: the number of cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--shard", o.shard, "Run only shard I of N (1-based), e.g. --shard 2/4")
      ->capture_default_str();
  cmd->add_flag("--render", o.render, "Render final.png and report.html for each run (slower)");
  cmd->add_flag("--force", o.force,
                "Write into a non-empty --out folder that hapsim did not write (no .hapsim mark)");
}

/// Checks every run's overrides, claims and locks `out`, runs what shard I/N lacks, then writes
/// results.jsonl, results.csv and summary.json over every run found there. Returns the exit code
/// (0 all reached, 1 some other outcome or missing, 3 a run failed to start or crashed).
int executeSweep(const scenarios::SweepSpec& spec, const SweepExecOptions& o);

/// result.json of a finished run, or null when there is none or it cannot be read.
nlohmann::json finishedRunResult(const std::filesystem::path& result_json);

}  // namespace hapsim::cli
