#include "planner/greedy_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "planner/feasibility.h"

namespace hapsim::planner {

GreedyLocalPlanner::GreedyLocalPlanner(const HapParams& params) : params_(params) {
  params_.validate();
}

Plan GreedyLocalPlanner::tick(const MapView& sensed, const Pose2& pose, const Eigen::Vector2d& goal,
                              const Budget& budget, Rng& rng) {
  (void)budget;  // a fixed fan: nothing to budget
  (void)rng;     // deterministic without it
  // the legs are judged with the operating area's edge as a wall: none leaves it
  const FencedMap map = fenced(sensed);
  Plan plan;
  plan.stats.tick = ++tick_;
  const double d = (goal - pose.xy).norm();
  if (!(goal == goal_)) {  // a new goal: the counters start again
    goal_ = goal;
    anchor_ = closest_ = d;
    no_way_ticks_ = no_progress_ticks_ = 0;
  }
  closest_ = std::min(closest_, d);
  plan.closest_approach = closest_;
  const double z0 = map.heightAt(pose.xy);
  plan.path.push_back({pose.xy.x(), pose.xy.y(), z0});
  if (d <= params_.goal_tolerance) {
    plan.status = PlanStatus::reached;
    return plan;
  }

  const double bearing = std::atan2(goal.y() - pose.xy.y(), goal.x() - pose.xy.x());
  double best_cost = std::numeric_limits<double>::infinity();
  Eigen::Vector2d best_end = pose.xy;
  for (int i = 0; i < kHeadings; ++i) {
    // 0, +Δ, -Δ, +2Δ, ...: nearest the goal's bearing first (ties keep the earlier)
    const int k = (i + 1) / 2 * (i % 2 == 1 ? 1 : -1);
    const double heading = bearing + k * (2.0 * kPi / kHeadings);
    const Eigen::Vector2d dir(std::cos(heading), std::sin(heading));
    for (double len : {std::min(kLookahead, d), 0.5 * std::min(kLookahead, d)}) {
      const Eigen::Vector2d end = pose.xy + len * dir;
      const int cells = static_cast<int>(std::ceil(len / map.resolution()));
      ++plan.stats.edge_checks;
      if (!checkEdge(map, pose.xy, end, params_, cells).ok()) continue;
      const double cost =
          (goal - end).norm() + kTurnWeight * std::fabs(wrapAngle(heading - pose.yaw));
      if (cost < best_cost) best_cost = cost, best_end = end;
      break;  // the longer feasible leg of this heading is the one judged
    }
  }

  if (closest_ < anchor_ - params_.progress_min_distance) {
    anchor_ = closest_;
    no_progress_ticks_ = 0;
  } else {
    ++no_progress_ticks_;
  }
  const bool no_way = !std::isfinite(best_cost);
  no_way_ticks_ = no_way ? no_way_ticks_ + 1 : 0;
  if (no_way_ticks_ >= params_.no_frontier_patience) {
    plan.status = PlanStatus::unreachable;
    plan.unreachable = UnreachableReason::no_frontier;
  } else if (params_.progress_patience > 0 && no_progress_ticks_ >= params_.progress_patience) {
    plan.status = PlanStatus::unreachable;
    plan.unreachable = UnreachableReason::no_progress;
  } else if (no_way) {
    plan.status = PlanStatus::no_frontier;  // stand still: the next scan may show a way
  } else {
    plan.status = PlanStatus::navigating;
    plan.subgoal = {SubgoalKind::local, best_end, best_cost, 0xFFFFFFFFu};
    plan.path.push_back({best_end.x(), best_end.y(), map.heightAt(best_end)});
  }
  if (plan.status == PlanStatus::unreachable)
    plan.events.push_back({PlanEventType::unreachable, SubgoalKind::none, goal, closest_});
  plan.stats.bytes = plan.stats.other_bytes = sizeof(*this);
  return plan;
}

}  // namespace hapsim::planner
