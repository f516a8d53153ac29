#pragma once
// DriveSession: the physical half of a drive, shared by the closed-loop runner and the validation
// trials, so both settle, step and follow at the same rates.
//
//   settle: brakes on, physics steps for settle_s (kSettleS in a run), before anything else
//   then every physics step (WorldDef::dt, 1/240 s): when the follower's period has come round,
//   Follower::command(path, pose) -> (v, omega) on the vehicle, held until the next period;
//   then one VehicleSim step (motors, Bullet, monitor)
//
// What is each caller's own stays with it: the runner's sensing, planner worker and logging, the
// trial's straight-edge path and its stop rules.

#include <Eigen/Geometry>
#include <functional>
#include <vector>

#include "core/map_view.h"
#include "engine/monitor.h"
#include "engine/terrain.h"
#include "engine/vehicle_def.h"
#include "engine/vehicle_sim.h"
#include "engine/world.h"
#include "planner/follower.h"

namespace hapsim::scenarios {

/// How long the vehicle, dropped onto the terrain, stands braked before a drive starts (s).
inline constexpr double kSettleS = 0.5;
/// The follower's command period (s); the command is held between updates.
inline constexpr double kFollowerPeriodS = 0.02;

/// One vehicle on one terrain with its path follower: the settle, the physics steps and the
/// follower's zero-order-hold command.
class DriveSession {
 public:
  /// The vehicle dropped at `start` (VehicleSim's), followed with `follower` every
  /// `follower_period` s of sim time (from the end of the settle). The follower knows the
  /// vehicle's tip geometry. The terrain must outlive the session.
  DriveSession(const engine::Terrain& terrain, const engine::VehicleDef& vehicle,
               const engine::StartPose& start, const planner::FollowerParams& follower,
               const engine::WorldDef& world = {}, const engine::MonitorDef& monitor = {},
               double follower_period = kFollowerPeriodS);
  /// The same with the vehicle's base frame at `base` (e.g. engine::restingPose()).
  DriveSession(const engine::Terrain& terrain, const engine::VehicleDef& vehicle,
               const Eigen::Isometry3d& base, const planner::FollowerParams& follower,
               const engine::WorldDef& world = {}, const engine::MonitorDef& monitor = {},
               double follower_period = kFollowerPeriodS);
  DriveSession(const DriveSession&) = delete;
  DriveSession& operator=(const DriveSession&) = delete;

  /// Brakes and steps for `seconds` (rounded to whole steps), or until `stop`, asked after each
  /// step, says so. The follower's first period starts when it ends.
  void settle(double seconds, const std::function<bool()>& stop = nullptr);
  /// Whether the follower's period has come round at the current sim time.
  bool followerDue() const { return sim_.time() + 1e-9 >= next_follow_; }
  /// The follower's command toward `path` on `view` (may be null) from the current pose, set on
  /// the vehicle and held until the next period. Call when followerDue().
  void follow(const std::vector<Eigen::Vector3d>& path, const MapView* view);
  /// One physics step with the command held.
  void step() { sim_.step(); }

  /// Physics steps in `period` (s), at least 1.
  long stepsEvery(double period) const;
  /// The physics step (s).
  double dt() const { return sim_.world().dt(); }
  /// The pose the monitor measured after the last step.
  planner::Pose2 pose() const;
  /// Sim time at the end of the settle (s).
  double startTime() const { return start_t_; }

  engine::VehicleSim& sim() { return sim_; }
  const engine::VehicleSim& sim() const { return sim_; }
  planner::Follower& follower() { return follower_; }

 private:
  engine::VehicleSim sim_;
  planner::Follower follower_;
  double follower_period_;
  double start_t_ = 0;      // sim time at the end of the settle (s)
  double next_follow_ = 0;  // sim time the follower is next due (s)
};

}  // namespace hapsim::scenarios
