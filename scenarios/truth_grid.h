#pragma once
// The true terrain as a height grid, for the oracle (planner/oracle.h) and oracle_length_m: the
// one place ground truth is handed to a planner.

#include <memory>

#include "core/grid_map.h"
#include "engine/ray_caster.h"
#include "planner/params.h"
#include "scenarios/sensing.h"

namespace hapsim::scenarios {

/// Heights (m) of the first surface (ground or obstacle) straight down at every cell centre of a
/// `resolution` m grid over the fence's area, aligned to multiples of the resolution like the
/// elevation map; cells whose centre lies outside the area are NaN (never entered).
std::shared_ptr<GridMap> sampleTruth(const engine::RayCaster& caster, const Fence& fence,
                                     double resolution);

/// The oracle's yardstick for a run: the summed shortest feasible path through the goals in
/// order (m), found = every leg has one.
struct OracleLength {
  bool found = false;
  double length_m = 0.0;
};
OracleLength oracleLength(const GridMap& truth, const Eigen::Vector2d& start,
                          const std::vector<Eigen::Vector2d>& goals, double goal_tolerance,
                          const planner::HapParams& params);

}  // namespace hapsim::scenarios
