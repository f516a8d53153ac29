#pragma once
// ScenarioHooks: what a scenario script does during a run (its on_start, on_tick and on_event,
// docs/lua-api.md), as the run loop sees it: plain C++ calls that read and change the run through
// a SimControl. The loop knows no script language; scenarios/lua_hooks.h is the Lua adapter.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "core/outcome.h"
#include "planner/hap.h"

namespace hapsim::engine {
class VehicleSim;
}  // namespace hapsim::engine

namespace hapsim::scenarios {

/// What the hooks can read and change; owned by the runner.
struct SimControl {
  engine::VehicleSim* sim = nullptr;
  // copies as of the last planner tick (the live map and planner may be busy on another thread)
  int known_cells = 0;
  double explored_fraction = 0;
  planner::PlanStats planner_stats;
  Eigen::Vector2d goal{0, 0};
  bool goal_changed = false;
  nlohmann::json log = nlohmann::json::object();
  std::optional<Outcome> stop_outcome;  // set by a hook to end the run
};

/// One event of a run (docs/lua-api.md, "Events"): what events.jsonl records and on_event gets.
struct RunEvent {
  using Value = std::variant<double, int, std::string>;
  double t = 0;      // sim time (s)
  std::string type;  // "subgoal_chosen", "goal_reached", "outcome", ...
  std::vector<std::pair<std::string, Value>> fields;
};

/// A scenario's calls into a run; each may throw InputError (a script error).
class ScenarioHooks {
 public:
  virtual ~ScenarioHooks() = default;
  /// Once, after the vehicle settled and before sensing and planning start.
  virtual void start(SimControl& sim) = 0;
  /// Every tick_every_s of sim time; `t` is the sim time (s).
  virtual void tick(SimControl& sim, double t) = 0;
  /// For every event, after events.jsonl got it.
  virtual void event(SimControl& sim, const RunEvent& event) = 0;
  /// The run is over and its SimControl goes: whatever a script kept of it must refuse to be used.
  virtual void ended() = 0;
};

}  // namespace hapsim::scenarios
