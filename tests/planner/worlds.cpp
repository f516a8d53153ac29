#include "tests/planner/worlds.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "planner/hap_planner.h"

namespace hapsim::planner::testing {
namespace {
using bench::kWallHeight;
constexpr double kRes = bench::kWorldRes;
}  // namespace

World flatWorld() {
  World w("flat", 240, 120, kRes);
  w.start = {3.0, 6.0};
  w.goal = {21.0, 6.0};
  w.fence();
  return w;
}

World rampWorld() {
  World w("ramp", 240, 120, kRes);
  const double slope = std::tan(degToRad(12.0));
  w.truth.fill([&](const Eigen::Vector2d& p) {
    return std::clamp(p.x() - 8.0, 0.0, 6.0) * slope;  // ramp from x = 8 to 14 m
  });
  w.start = {3.0, 6.0};
  w.goal = {21.0, 6.0};
  w.fence();
  return w;
}

World wallWorld() {
  World w("wall", 240, 160, kRes);
  w.block({12.0, -1.0}, {12.3, 11.0}, kWallHeight);  // gap for y > 11 m
  w.start = {4.0, 5.0};
  w.goal = {20.0, 5.0};
  w.fence();
  return w;
}

World holeWorld() {
  World w("hole", 240, 140, kRes);
  w.block({9.0, 4.0}, {15.0, 10.0}, GridMap::kUnknown);
  w.start = {3.0, 7.0};
  w.goal = {21.0, 7.0};
  w.fence();
  return w;
}

World deadEndWorld() {
  World w("dead_end", 320, 220, kRes);
  // corridor interior y in [8, 12], x in [6, 20]; walls 0.3 m thick; open to the west
  w.block({6.0, 12.0}, {20.3, 12.3}, kWallHeight);
  w.block({6.0, 7.7}, {20.3, 8.0}, kWallHeight);
  w.block({20.0, 7.7}, {20.3, 12.3}, kWallHeight);
  w.start = {8.5, 10.0};
  w.goal = {26.0, 10.0};
  w.fence();
  return w;
}

LoopResult runClosedLoop(const World& world, const HapParams& params,
                         const FollowerParams& follower_params, std::uint64_t seed,
                         const LoopConfig& config,
                         const std::function<void(const Hap&, const Plan&)>& observer) {
  HapPlanner hap("hap", params);
  std::function<void(const Plan&)> see;
  if (observer) see = [&](const Plan& plan) { observer(hap.hap(), plan); };
  return runPlannerLoop(world, hap, params.window_size, follower_params, seed, config, see);
}

LoopResult runPlannerLoop(const World& world, Planner& planner, double window_m,
                          const FollowerParams& follower_params, std::uint64_t seed,
                          const LoopConfig& config,
                          const std::function<void(const Plan&)>& observer) {
  LoopResult out;
  Follower follower(follower_params);
  Rng rng(seed);
  RevealingMap map(world, window_m, config.sensor_radius);
  Pose2 pose{world.start, world.start_yaw};
  double v = 0.0;
  const double h = config.dt / config.substeps;
  out.trajectory.push_back(pose.xy);
  for (int t = 0; t < config.max_ticks; ++t) {
    map.update(pose.xy);
    const Plan plan = planner.tick(map, pose, world.goal, config.budget, rng);
    out.ticks = t + 1;
    out.status = plan.status;
    out.unreachable = plan.unreachable;
    out.last_stats = plan.stats;
    for (const PlanEvent& e : plan.events)
      if (e.type == PlanEventType::subgoal_chosen && e.kind == SubgoalKind::global)
        ++out.global_subgoals;
    if (plan.global) ++out.global_ticks;
    if (observer) observer(plan);
    if (config.invariant_every > 0 && t % config.invariant_every == 0 &&
        out.invariant_error.empty())
      out.invariant_error = planner.checkInvariants();
    if (plan.status == PlanStatus::reached) {
      out.reached = true;
      break;
    }
    if (plan.status == PlanStatus::unreachable) break;
    for (int k = 0; k < config.substeps; ++k) {
      const Command c = follower.command(plan.path, pose, v, h, &map);
      v = c.v;
      pose.yaw = wrapAngle(pose.yaw + c.omega * h);
      const Eigen::Vector2d step = v * h * Eigen::Vector2d(std::cos(pose.yaw), std::sin(pose.yaw));
      pose.xy += step;
      out.distance += step.norm();
      out.trajectory.push_back(pose.xy);
      out.entered_blocked = out.entered_blocked || world.isBlocked(pose.xy);
    }
  }
  out.hazards = static_cast<int>(out.last_stats.hazards);
  return out;
}

}  // namespace hapsim::planner::testing
