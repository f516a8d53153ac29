#pragma once
// The part of `hapsim sweep` that `hapsim benchmark` shares: run a list of runs as separate
// `hapsim run` processes, a few at a time, resumable, and collect results.jsonl, results.csv and
// summary.json.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scenarios/sweep.h"

namespace hapsim::cli {

struct SweepExecOptions {
  std::filesystem::path out;  // the sweep folder
  int jobs = 0;               // 0 = the number of cores
  std::string shard = "1/1";  // I/N or env
  bool render = false;
  bool force = false;
  bool strict = false;               // exit 1 unless every run of the sweep is present and reached
  bool merge = false;                // start nothing: rebuild the results from the runs present
  int emit_sbatch = 0;               // > 0: write Slurm scripts for this many shards, run nothing
  std::vector<std::string> set;      // --set key.path=value for every run, after its own
  const char* what = "sweep";        // names the command in messages
  std::vector<std::string> command;  // this command for --emit-sbatch, without batch options
};

/// Declares the options every batch command (sweep, benchmark) has on `cmd`: --jobs, --shard,
/// --render, --force, --strict, --merge, --emit-sbatch, --set, into the fields of those names.
template <class Options>
void addBatchOptions(CLI::App* cmd, Options& o) {
  cmd->add_option("--jobs", o.jobs, "Runs at a time (default: the number of cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--shard", o.shard,
                  "Run only shard I of N (1-based), e.g. --shard 2/4; env: from the scheduler's "
                  "variables (Slurm, Kubernetes, AWS Batch; docs/cluster.md)")
      ->capture_default_str();
  cmd->add_flag("--render", o.render, "Render final.png and report.html for each run (slower)");
  cmd->add_flag("--force", o.force,
                "Write into a non-empty --out folder that hapsim did not write (no .hapsim mark)");
  cmd->add_flag("--strict", o.strict,
                "Exit 1 unless every run of the sweep is present and reached (default: 0 once "
                "this shard's runs completed, whatever their outcomes)");
  cmd->add_flag("--merge", o.merge,
                "Start no run: rebuild the results from the run folders present and list the "
                "missing ones (exit 1 when some are)");
  cmd->add_option("--emit-sbatch", o.emit_sbatch,
                  "Write a Slurm array script of N shards, a merge job (afterany) and submit.sh "
                  "into <out>/slurm/, and run nothing")
      ->check(CLI::Range(1, 100000));
  cmd->get_option("--merge")->excludes("--emit-sbatch");
  cmd->add_option("--set", o.set,
                  "key.path=value for every run, after the run's own set (repeatable); the "
                  "folder keeps them, and a folder made with others is refused");
}

/// Adds `set` to every run's overrides and checks them, claims and locks `out` (refused when its
/// runs were made with another `set`; `out`/set.txt keeps it), runs what shard I/N lacks
/// (nothing with merge), then writes results.jsonl, results.csv and summary.json over every run
/// found there. Returns the exit code: 3 a run failed to start or crashed; with merge 1 when runs
/// are missing; with strict 1 unless every run is present and reached; otherwise 0. With
/// emit_sbatch writes the Slurm scripts instead and returns 0.
int executeSweep(const scenarios::SweepSpec& spec, const SweepExecOptions& o);

/// Copies the batch options every command shares from `from` into `e`.
template <class Options>
void copyBatchOptions(const Options& from, SweepExecOptions& e) {
  e.jobs = from.jobs;
  e.shard = from.shard;
  e.render = from.render;
  e.force = from.force;
  e.strict = from.strict;
  e.merge = from.merge;
  e.emit_sbatch = from.emit_sbatch;
  e.set = from.set;
}

/// result.json of a finished run, or null when there is none or it cannot be read.
nlohmann::json finishedRunResult(const std::filesystem::path& result_json);

}  // namespace hapsim::cli
