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

}  // namespace hapsim::scenarios
