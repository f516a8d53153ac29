#include "planner/example_planner.h"

#include <algorithm>
#include <cmath>

#include "planner/feasibility.h"

namespace hapsim::planner {
namespace {
// the leg judged each tick is at most this long (m): beyond it the map rarely knows the ground
constexpr double kLegMax = 3.0;
}  // namespace

StraightLinePlanner::StraightLinePlanner(const HapParams& params) : params_(params) {
  params_.validate();  // throws std::invalid_argument: the registry turns it into exit 2
}

Plan StraightLinePlanner::tick(const MapView& sensed, const Pose2& pose,
                               const Eigen::Vector2d& goal, const Budget& budget, Rng& rng) {
  (void)budget;  // one edge check a tick: nothing to budget
  (void)rng;     // deterministic without random numbers
  // the leg is judged with the operating area's edge as a wall
  const FencedMap map = fenced(sensed);
  Plan plan;
  const Eigen::Vector2d to_goal = goal - pose.xy;
  const double d = to_goal.norm();
  plan.closest_approach = d;
  plan.path.push_back({pose.xy.x(), pose.xy.y(), map.heightAt(pose.xy)});
  if (d <= params_.goal_tolerance) {
    plan.status = PlanStatus::reached;
    return plan;
  }
  // the leg toward the goal, as far as the map reaches (kLegMax at most)
  const double len = std::min(d, kLegMax);
  const Eigen::Vector2d end = pose.xy + to_goal * (len / d);
  const int cells = static_cast<int>(std::ceil(len / map.resolution()));
  plan.stats.edge_checks = 1;
  if (checkEdge(map, pose.xy, end, params_, cells).ok()) {
    blocked_ticks_ = 0;
    plan.status = PlanStatus::navigating;
    plan.subgoal = {SubgoalKind::goal, goal, d, 0xFFFFFFFFu};
    plan.path.push_back({end.x(), end.y(), map.heightAt(end)});
    return plan;
  }
  // blocked: stand still (the path is the robot alone); give up after the patience
  if (++blocked_ticks_ >= params_.no_frontier_patience) {
    plan.status = PlanStatus::unreachable;
    plan.unreachable = UnreachableReason::no_frontier;
  } else {
    plan.status = PlanStatus::no_frontier;
  }
  return plan;
}

}  // namespace hapsim::planner
