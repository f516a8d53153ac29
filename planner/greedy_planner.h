#pragma once
// planner::GreedyLocalPlanner ("greedy_local"): the classic mapless baseline, a goal-biased local
// planner without memory.
//
// Every tick it fans kHeadings straight legs out of the robot, nearest the goal's bearing first,
// each kLookahead long (or to the goal, or half as long when the full leg fails), keeps those the
// current map passes with HAP's own checkEdge, and drives the one whose end is nearest the goal
// (plus kTurnWeight per radian of turn). No tree, no graph, no hazards: nothing but two counters
// survives a tick, so it falls into every local minimum a wall or a dead end makes; it gives up
// as HAP does (no feasible leg for no_frontier_patience ticks, or no progress for
// progress_patience ticks).

#include <cstdint>

#include "planner/planner.h"

namespace hapsim::planner {

class GreedyLocalPlanner final : public Planner {
 public:
  /// Uses the feasibility fields, goal_tolerance and the two patience budgets of `params`.
  explicit GreedyLocalPlanner(const HapParams& params);

  std::string name() const override { return "greedy_local"; }
  Plan tick(const MapView& map, const Pose2& pose, const Eigen::Vector2d& goal,
            const Budget& budget, Rng& rng) override;

  static constexpr int kHeadings = 32;         ///< legs in the fan (every 11.25°)
  static constexpr double kLookahead = 2.0;    ///< leg length (m)
  static constexpr double kTurnWeight = 0.25;  ///< cost of turning (m per rad)

 private:
  HapParams params_;
  std::uint64_t tick_ = 0;
  int no_way_ticks_ = 0;       // ticks in a row without a feasible leg
  int no_progress_ticks_ = 0;  // ticks since the closest approach last shrank enough
  double anchor_ = 0.0;        // closest approach at the last progress (m)
  double closest_ = 0.0;
  Eigen::Vector2d goal_{std::nan(""), std::nan("")};
};

}  // namespace hapsim::planner
