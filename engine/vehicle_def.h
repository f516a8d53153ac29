#pragma once
// VehicleDef: everything that defines a wheeled skid-steer vehicle, in SI units.
//
// The default is an AgileX Scout 2.0-like robot: 930 x 699 x 349 mm overall, ~68 kg, wheelbase
// 498 mm, track 582 mm, wheel radius 0.165 m. Frame: x forward, y left, z up; the vehicle's origin
// is on the ground under the geometric centre of the four wheels.

#include <optional>
#include <string>

namespace hapsim::engine {

/// How a wheel is attached to the chassis.
enum class Axle {
  kRigid,      // btHingeConstraint: a rigid axle, no suspension (matches the rigid-body statics)
  kSuspended,  // btHinge2Constraint: hinge plus a vertical spring-damper (travel limited)
};

/// Collision shape of a wheel.
enum class WheelShape {
  kCylinder,  // flat tread of width wheel_width: tips about the outer tread edge
  kSphere,    // point contact under the wheel centre: tips about the contact point
};

/// How cylinder wheels meet ground triangles (heightfield and mesh).
enum class WheelContact {
  kGjk,       // Bullet's general convex-triangle algorithm (GJK), one point per triangle
  kAnalytic,  // engine/wheel_contact.h: the tread line clipped to the triangle, closed form
};

/// The wheel contact's name in scripts, flags and JSON: "gjk" or "analytic".
inline const char* toString(WheelContact c) {
  return c == WheelContact::kAnalytic ? "analytic" : "gjk";
}

struct VehicleDef {
  std::string name = "scout2";

  // body
  double mass = 68.0;               // total mass, wheels included (kg)
  double wheel_mass = 2.0;          // each of 4 wheels (kg)
  double length = 0.930;            // overall length (m)
  double width = 0.699;             // overall width, wheels included (m)
  double height = 0.349;            // overall height above flat ground (m)
  double ground_clearance = 0.135;  // chassis bottom above flat ground (m)
  double com_height = 0.25;         // centre of mass of the whole vehicle above flat ground (m)
  double com_x = 0.0;               // centre of mass ahead of the wheelbase centre (m)

  // wheels
  double wheelbase = 0.498;     // front-rear axle distance (m)
  double track = 0.582;         // left-right wheel centre distance (m)
  double wheel_radius = 0.165;  // (m)
  double wheel_width = 0.117;   // tread width (m)
  WheelShape wheel_shape = WheelShape::kCylinder;
  Axle axle = Axle::kRigid;
  std::optional<WheelContact> wheel_contact;  // cylinder wheels' contact; none: the world's

  // suspension (kSuspended only)
  double suspension_travel = 0.04;     // +- travel from rest (m)
  double suspension_stiffness = 6000;  // per wheel (N/m); Bullet caps k at m_red/(16 dt^2)
  double suspension_damping = 300;     // per wheel (N s/m)

  // drive
  double wheel_friction = 1.0;     // μ of the tyre; Bullet's contact μ is tyre μ x ground μ
  double motor_torque_max = 40.0;  // per wheel (N m)
  double speed_max = 1.5;          // forward speed limit (m/s)
  double yaw_rate_max = 1.5;       // (rad/s)
};

/// The default vehicle (Scout 2.0-like, rigid axles, cylinder wheels).
inline VehicleDef defaultScout2() { return VehicleDef{}; }

/// Throws InputError naming `where` (e.g. "vehicle") and the first invalid field.
void validate(const VehicleDef& def, const std::string& where);

/// Analytic stability numbers of a rigid vehicle on a plane (for rigs and reports).
struct VehicleStatics {
  double lateral_lever = 0;     // horizontal distance CoM -> lateral tip axis (m)
  double tip_deg = 0;           // atan(lateral_lever / com_height)
  double rear_lever = 0;        // CoM -> rear contact line (m), nose-up pitch-over
  double pitch_over_deg = 0;    // atan(rear_lever / com_height)
  double torque_climb_deg = 0;  // asin(4 torque / (r m g)), 90 when torque is never the limit
};

/// Statics of `def` under gravity g (m/s^2).
VehicleStatics computeStatics(const VehicleDef& def, double gravity = 9.81);

}  // namespace hapsim::engine
