#pragma once
// A sweep script: a list of runs (scenario x overrides x seeds), expanded in a fixed order.
//
//   return {
//     name = "robustness",
//     runs = {                                   -- explicit entries ...
//       { scenario = "hills.lua", label = "h1", set = { ["start.x"] = -12, ["goal.x"] = 12 },
//         seeds = { 1, 2, 3 } },
//     },
//     grid = {                                   -- ... and/or a grid: every combination
//       scenarios = { "hills.lua", "forest.lua" },
//       params = { ["planner.slope_max_deg"] = { 15, 20, 25 } },
//       seeds = { 1, 2, 3 },
//     },
//   }
// Scenario paths are relative to the sweep script's folder.

#include <cstdint>
#include <string>
#include <vector>

#include "scenarios/scenario.h"

namespace hapsim::scenarios {

/// One run of a sweep.
struct SweepRun {
  std::string id;        // unique, file-name safe: "<label>-s<seed>"
  std::string group;     // the id without the seed (runs that differ only by seed)
  std::string scenario;  // path of the scenario script
  std::vector<Override> overrides;
  uint64_t seed = 1;
};

struct SweepSpec {
  std::string name;
  std::string file;
  std::vector<SweepRun> runs;  // in a fixed order: entries first, then the grid
};

/// Loads and expands a sweep script; throws InputError("file:line: ...") on bad input (including
/// a scenario file that does not exist and duplicate ids).
SweepSpec loadSweep(const std::string& path);

/// The same sweep with every group's seeds replaced by `seeds` (each group's runs where its first
/// run was, one per seed in the order given): the sweep a copy of the script would give with
/// `seeds = { ... }` in every entry and grid, e.g. to check a change on another seed set.
/// Throws InputError naming `flag` when `seeds` is empty or holds a seed twice.
SweepSpec withSeeds(const SweepSpec& spec, const std::vector<uint64_t>& seeds,
                    const std::string& flag = "--seeds");

/// A benchmark suite: planners x tasks x seeds (`hapsim benchmark`, docs/cli.md).
///
///   return {
///     name = "benchmark",
///     planners = { "hap", "oracle", "greedy_local" },    -- registered names (planner/registry.h)
///     seeds = { 1, 2 },
///     set = { ["limits.sim_time_s"] = 120 },             -- for every task (optional)
///     tasks = {
///       { name = "hills_diag", scenario = "hills.lua", set = { ["goal.x"] = 12 } },
///     },
///   }
/// A run is task x planner x seed, id "<task>-<planner>-s<seed>", group "<task>-<planner>"; its
/// overrides are the suite's `set`, the task's `set`, then planner.name.
struct BenchmarkRun {
  std::string task, planner;
};
struct BenchmarkSpec {
  std::string name;
  std::vector<std::string> planners;  // in the suite's (or --planners') order
  std::vector<std::string> tasks;     // in the suite's order
  SweepSpec sweep;                    // the runs, in a fixed order: task, planner, seed
  std::vector<BenchmarkRun> runs;     // parallel to sweep.runs
};

/// Loads and expands a benchmark suite. `planners`, when not empty, replaces the suite's list.
/// Throws InputError("file:line: ...") on bad input (an unknown planner names itself and the
/// known ones).
BenchmarkSpec loadBenchmark(const std::string& path, const std::vector<std::string>& planners = {});

}  // namespace hapsim::scenarios
