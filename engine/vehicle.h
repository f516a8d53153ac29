#pragma once
// Vehicle: a skid-steer robot of five Bullet rigid bodies — a chassis and four wheels on hinge
// constraints with velocity motors — driven by a differential (v, omega) command.
//
// Wheel order: 0 front-left, 1 front-right, 2 rear-left, 3 rear-right.

#include <array>

#include "engine/vehicle_def.h"
#include "engine/world.h"

namespace hapsim::engine {

/// A differential drive command: forward speed (m/s) and yaw rate (rad/s, CCW positive).
struct DriveCommand {
  double v = 0;
  double omega = 0;
};

class Vehicle {
 public:
  static constexpr int kWheels = 4;

  /// Builds the vehicle in `world` with its base frame (origin on the ground under the wheel
  /// centre, x forward, z up) at `base_pose`; the wheels start `drop_m` above that ground.
  Vehicle(World& world, const VehicleDef& def, const Eigen::Isometry3d& base_pose,
          double drop_m = 0.005);
  Vehicle(const Vehicle&) = delete;
  Vehicle& operator=(const Vehicle&) = delete;

  /// Sets the command, clamped to the speed limits. It is applied at once: the vehicle is the
  /// plant, whose wheel motors are limited only by their torque; acceleration is limited by
  /// whoever drives it (planner::Follower in a run, the rig's own ramp in engine/rigs.h).
  void setCommand(const DriveCommand& command);
  /// Holds every wheel at zero speed (motor brake), dropping the command.
  void brake();
  /// Call before each World::step(): sets the wheel motors from the command.
  void preStep();

  /// The command applied, after the speed limits (m/s, rad/s).
  DriveCommand applied() const { return applied_; }
  const VehicleDef& def() const { return def_; }

  /// Pose of the chassis centre of mass.
  Eigen::Isometry3d chassisPose() const;
  /// Pose of the base frame (ground point under the wheel centre, chassis-fixed axes).
  Eigen::Isometry3d basePose() const;
  /// Centre of mass of the whole vehicle, wheels included (m, world).
  Eigen::Vector3d centerOfMass() const;
  Eigen::Vector3d linearVelocity() const;   // chassis (m/s, world)
  Eigen::Vector3d angularVelocity() const;  // chassis (rad/s, world)
  /// Speed along the chassis x axis (m/s).
  double forwardSpeed() const;

  btRigidBody* chassis() const { return chassis_; }
  btRigidBody* wheel(int i) const { return wheels_[i]; }
  /// Index 0..3 if `o` is one of the wheels, -1 for the chassis or anything else.
  int wheelIndex(const btCollisionObject* o) const;
  /// True if `o` is the chassis or a wheel.
  bool isPart(const btCollisionObject* o) const { return o == chassis_ || wheelIndex(o) >= 0; }

  /// Wheel centre in the base frame (m).
  Eigen::Vector3d wheelMount(int i) const;

 private:
  void setWheelSpeed(int i, double omega_rad_s, double torque_max);

  World& world_;
  VehicleDef def_;
  double chassis_com_height_ = 0;  // chassis-only CoM above the base frame (m)
  btRigidBody* chassis_ = nullptr;
  std::array<btRigidBody*, kWheels> wheels_{};
  std::array<btTypedConstraint*, kWheels> joints_{};
  DriveCommand applied_;
};

}  // namespace hapsim::engine
