#pragma once
// Hand-made worlds and a tiny kinematic closed loop for the planner's scenario tests and the
// planner picture test; test code, never in the hapsim binary. The real runner drives the Bullet
// vehicle and the engine's elevation map instead.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "bench/shared/planner_world.h"
#include "core/grid_map.h"
#include "planner/follower.h"
#include "planner/hap.h"
#include "planner/planner.h"

namespace hapsim::planner::testing {

// the world type and its revealing map are the benches' too (bench/shared/planner_world.h)
using bench::RevealingMap;
using bench::World;

/// 24 x 12 m flat ground, goal 18 m away.
World flatWorld();
/// Flat, then a 12° ramp rising 1.3 m, then a plateau with the goal.
World rampWorld();
/// A 1 m high wall across the way with a gap at its north end.
World wallWorld();
/// A 6 x 6 m region that is never observed (NaN) between start and goal.
World holeWorld();
/// A 4 m wide corridor, open to the west, that dead-ends short of the goal: the robot starts
/// inside, explores it, must take a global subgoal and a graph path back out and around.
World deadEndWorld();
/// Settings of the closed loop.
struct LoopConfig {
  int max_ticks = 4000;        ///< planner ticks before giving up
  double dt = 0.1;             ///< planner period (s)
  int substeps = 5;            ///< follower steps per planner tick
  double sensor_radius = 5.0;  ///< m
  Budget budget;
  int invariant_every = 0;  ///< call Hap::checkInvariants() every N ticks (0 = never)
};

/// What happened in one closed-loop run.
struct LoopResult {
  PlanStatus status = PlanStatus::navigating;
  UnreachableReason unreachable = UnreachableReason::none;  ///< why, when status is unreachable
  bool reached = false;
  int ticks = 0;
  double distance = 0.0;                    ///< driven (m)
  std::vector<Eigen::Vector2d> trajectory;  ///< one pose per follower step
  int global_subgoals = 0;                  ///< global subgoals chosen
  int global_ticks = 0;                     ///< ticks whose path ran on the graph
  int hazards = 0;
  bool entered_blocked = false;
  std::string invariant_error;  ///< first failure of checkInvariants(), "" if none
  PlanStats last_stats;
};

/// Drives a unicycle robot (perfect tracking of the follower's commands) with the planner in
/// the loop, from world.start to world.goal. `observer` sees every tick.
LoopResult runClosedLoop(const World& world, const HapParams& params,
                         const FollowerParams& follower, std::uint64_t seed,
                         const LoopConfig& config = {},
                         const std::function<void(const Hap&, const Plan&)>& observer = {});

/// The same loop with any Planner (planner/registry.h); `window_m` is the revealed map's size.
/// A planner that usesGroundTruth() must have been given world.truth already.
LoopResult runPlannerLoop(const World& world, Planner& planner, double window_m,
                          const FollowerParams& follower, std::uint64_t seed,
                          const LoopConfig& config = {},
                          const std::function<void(const Plan&)>& observer = {});

}  // namespace hapsim::planner::testing
