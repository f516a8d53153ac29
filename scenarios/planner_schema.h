#pragma once
// The Lua schema of the `planner` table: which planner (`name`, planner/registry.h), the mode,
// every HapParams field (names as in docs/planner.md), the per-tick iteration budgets and the path
// follower.
//
//   planner = { name = "hap", mode = "hap", slope_max_deg = 20, meta_segments = 8,
//               budget = { iterations = 200 }, follower = { max_speed = 0.8 } }

#include <string>

#include "planner/params.h"

namespace hapsim::scenarios {

class TableReader;

/// Everything the `planner` table sets.
struct PlannerSpec {
  std::string name = "hap";  // a registered planner (planner/registry.h)
  planner::HapParams params;
  planner::Budget budget;
  planner::FollowerParams follower;
};

/// Reads a planner table on top of `base` (all keys checked, then HapParams/FollowerParams
/// validate(), whose message is turned into a file:line error).
PlannerSpec readPlanner(TableReader& t, const PlannerSpec& base = {});

}  // namespace hapsim::scenarios
