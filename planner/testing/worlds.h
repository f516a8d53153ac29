#pragma once
// Hand-made worlds and a tiny kinematic closed loop, for the planner's scenario tests and the
// planner benchmark (one set of builders feeds both). Not part of the planner library proper:
// the real runner drives the Bullet vehicle and the engine's elevation map instead.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "planner/follower.h"
#include "planner/grid_map.h"
#include "planner/hap.h"
#include "planner/planner.h"

namespace hapsim::planner::testing {

/// Ground truth for one scenario: heights (NaN = never observable), start, goal, and the cells
/// the robot must never stand on (walls, holes).
struct World {
  std::string name;
  GridMap truth;
  std::vector<std::uint8_t> blocked;  ///< per truth cell, 1 = wall or hole
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  double start_yaw = 0.0;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();

  World(std::string n, int cols, int rows, double res);
  /// True if p (m) lies on a blocked cell.
  bool isBlocked(const Eigen::Vector2d& p) const;
  /// Marks the cells of the box [lo, hi] (m) blocked with height h (NaN for a hole).
  void block(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, float h);
};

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
/// Rolling hills with rocks, `length` m long and 16 m wide: the benchmark drive.
World hillsWorld(double length);

/// A robot-centred window over a World, showing only cells that have come within the sensor
/// radius of the robot (no occlusion). Implements MapView like the engine's elevation map.
class RevealingMap final : public MapView {
 public:
  RevealingMap(const World& world, double window_m, double sensor_radius);
  /// Moves the window to the robot (cell-aligned) and reveals the cells around it.
  void update(const Eigen::Vector2d& robot);

  double resolution() const override { return res_; }
  int cols() const override { return n_; }
  int rows() const override { return n_; }
  Eigen::Vector2d origin() const override { return origin_; }
  float height(int ix, int iy) const override;

 private:
  const World* world_;
  double res_;
  int n_;
  double sensor_radius_;
  int off_x_ = 0, off_y_ = 0;  // truth index of window cell (0, 0)
  Eigen::Vector2d origin_;
  std::vector<std::uint8_t> seen_;  // per truth cell
};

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
