#pragma once
// VehicleSim: one vehicle on one terrain, stepped in lockstep — the physical half of a run.
//
// step() = vehicle motors <- command (speed limits only), one Bullet step, monitor update.
// Owns the World; the Terrain is the caller's and must outlive the sim.

#include <cstdint>

#include "engine/monitor.h"
#include "engine/terrain.h"
#include "engine/terrain_shape.h"
#include "engine/vehicle.h"

namespace hapsim::engine {

/// A start pose on the ground: x, y (m) and heading (rad, CCW from +x).
struct StartPose {
  double x = 0, y = 0, yaw = 0;
};

class VehicleSim {
 public:
  VehicleSim(const Terrain& terrain, const VehicleDef& vehicle, const StartPose& start,
             const WorldDef& world = {}, const TerrainCollisionOptions& collision = {},
             const MonitorDef& monitor = {});
  /// The same with the vehicle's base frame at `base` (e.g. restingPose()): it starts a spawn
  /// drop above that pose.
  VehicleSim(const Terrain& terrain, const VehicleDef& vehicle, const Eigen::Isometry3d& base,
             const WorldDef& world = {}, const TerrainCollisionOptions& collision = {},
             const MonitorDef& monitor = {});

  /// One physics step.
  void step();
  /// Steps until `seconds` more of sim time have passed or an outcome is detected.
  void run(double seconds);

  World& world() { return world_; }
  const World& world() const { return world_; }
  Vehicle& vehicle() { return *vehicle_; }
  const Vehicle& vehicle() const { return *vehicle_; }
  const Monitor& monitor() const { return monitor_; }
  double time() const { return world_.time(); }

  /// FNV-1a of every body's pose and velocity (bit-exact, for determinism checks).
  uint64_t stateHash() const;

 private:
  World world_;
  Monitor monitor_;
  std::unique_ptr<Vehicle> vehicle_;
};

/// Base pose for a vehicle standing at `start` on the ground: heading `yaw`, level, z at the
/// highest ground point under its wheels. Throws InputError when (x, y) is off the terrain.
Eigen::Isometry3d placeOnGround(const Terrain& terrain, const VehicleDef& vehicle,
                                const StartPose& start);

/// Base pose for a vehicle at rest on sloped ground at `start`: tilted to the least-squares plane
/// through the ground heights at its wheel contact points and centre, heading `yaw` in that
/// plane, raised until no contact point is below the ground. A vehicle dropped level on a steep
/// slope (placeOnGround) falls onto it; this one settles from a few millimetres. Throws
/// InputError when (x, y) is off the terrain.
Eigen::Isometry3d restingPose(const Terrain& terrain, const VehicleDef& vehicle,
                              const StartPose& start);

}  // namespace hapsim::engine
