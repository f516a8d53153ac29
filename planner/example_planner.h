#pragma once
// planner::StraightLinePlanner ("example_straight"): the example of docs/planner.md, a whole
// planner in one small class. It drives straight at the goal while the map shows that leg
// feasible, and gives up when it has not for no_frontier_patience ticks.

#include "planner/planner.h"

namespace hapsim::planner {

class StraightLinePlanner final : public Planner {
 public:
  explicit StraightLinePlanner(const HapParams& params);

  std::string name() const override { return "example_straight"; }
  Plan tick(const MapView& map, const Pose2& pose, const Eigen::Vector2d& goal,
            const Budget& budget, Rng& rng) override;

 private:
  HapParams params_;       // feasibility (α, β, strip), goal_tolerance, no_frontier_patience
  int blocked_ticks_ = 0;  // ticks in a row the straight leg failed
};

}  // namespace hapsim::planner
