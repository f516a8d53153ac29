#pragma once
// Test rigs for the vehicle's stability and gradeability (docs/engine.md "Rigs").
//
// Every rig tilts *gravity* instead of the ground: the vehicle stands on a flat static plate and
// the gravity vector rotates, which is the same physics as a tilting table and keeps the plate
// static (no kinematic-body motion to integrate). "Roll relative to the table" is then simply the
// vehicle's roll.

#include <vector>

#include "engine/vehicle_def.h"
#include "engine/world.h"

namespace hapsim::engine {

/// The ground a rig's vehicle stands on.
struct RigGround {
  // false: a static box; true: a flat heightfield of 0.1 m triangles, met by the wheels as they
  // meet terrain (so `wheel_contact` applies)
  bool triangles = false;
  WheelContact wheel_contact = WorldDef{}.wheel_contact;
};

struct TiltTableDef {
  double fast_rate_deg_s = 5.0;  // tilt rate up to start_slow_deg (deg/s)
  double start_slow_deg = 25.0;  // from here on the tilt is quasi-static
  double rate_deg_s = 0.5;       // quasi-static rate (deg/s), <= 1 per SAE J2180
  double max_deg = 80.0;         // give up above this
  double table_friction = 1.5;   // plate μ (the product with the tyre μ is the contact μ)
  double chock_height = 0.03;    // rail against the downhill wheels (m); none for sphere wheels
  double lift_load_fraction = 0.002;  // lifted when the uphill wheels carry less than this x m g
  double tipped_roll_deg = 5;         // tipped when the vehicle has rotated this far off the plate
  RigGround ground;
};

struct TiltResult {
  double lift_deg = 0;  // table angle at which the uphill wheels last lost contact before the tip
  double tip_deg = 0;   // table angle at which the rotation off the plate passed tipped_roll_deg
  bool tipped = false;  // false if max_deg was reached first
};

/// Lateral tilt table: the vehicle stands across the slope (tips towards its right side).
TiltResult tiltLateral(const VehicleDef& vehicle, const TiltTableDef& def = {});
/// Longitudinal tilt table, nose up: the vehicle faces uphill with its wheels braked and tips
/// backwards over its rear axle.
TiltResult tiltPitch(const VehicleDef& vehicle, const TiltTableDef& def = {});

struct InclineDef {
  double command_speed = 0.5;   // (m/s)
  double command_accel = 0.5;   // ramp of the command (m/s^2)
  double measure_from_s = 2.0;  // average the speed over [from, to]
  double measure_to_s = 6.0;
  double climb_fraction = 0.5;   // climbs when it averages at least this x command_speed
  double ground_friction = 1.0;  // plate μ; the tyre μ is the swept variable
  double resolution_deg = 0.15;  // bisection stops at this bracket width
  double max_deg = 60.0;
  RigGround ground;
};

/// True if the vehicle climbs a grade of `grade_deg` with tyre μ = `mu`.
bool climbs(const VehicleDef& vehicle, double mu, double grade_deg, const InclineDef& def = {});
/// The steepest grade (deg) it climbs with tyre μ = `mu`, by bisection.
double maxClimbDeg(const VehicleDef& vehicle, double mu, const InclineDef& def = {});

}  // namespace hapsim::engine
