#pragma once
// The planner registry: every planner a scenario (`planner.name`) or the CLI (`--planner`) can
// choose, by name. Built-in entries are listed in registry.cpp; registerPlanner() adds more at
// run time (a program of one's own that links hapsim::planner).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "planner/params.h"
#include "planner/planner.h"

namespace hapsim::planner {

/// One registered planner.
struct PlannerInfo {
  std::string name;     ///< [a-z0-9_]+, unique
  std::string summary;  ///< one line for --help and the docs
  /// Changes it makes to the scenario's HapParams before make() (an ablation's switches); the
  /// resolved values are what result.json lists. May be empty.
  std::function<void(HapParams&)> adjust;
  /// Builds the planner from the (adjusted) parameters; throws std::invalid_argument on bad ones.
  std::function<std::unique_ptr<Planner>(const HapParams&)> make;
  bool ground_truth = false;  ///< it is given the true terrain (the oracle)
};

/// All planners, built-ins first, in registration order.
const std::vector<PlannerInfo>& planners();
/// The entry of `name`, nullptr when there is none.
const PlannerInfo* findPlanner(const std::string& name);
/// "hap, full_tree, ..." for error messages.
std::string plannerNames();
/// Adds a planner; throws std::invalid_argument on a bad or duplicate name.
void registerPlanner(PlannerInfo info);
/// `params` after the planner's adjust(). Throws std::invalid_argument naming an unknown planner
/// and the known ones.
HapParams effectiveParams(const std::string& name, const HapParams& params);
/// Builds planner `name`. Throws std::invalid_argument ("planner 'x' is not known: expected one
/// of ...") for an unknown name, or the planner's own message for bad parameters.
std::unique_ptr<Planner> makePlanner(const std::string& name, const HapParams& params);

}  // namespace hapsim::planner
