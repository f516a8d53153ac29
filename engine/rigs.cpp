#include "engine/rigs.h"

#include <cmath>

#include "core/units.h"
#include "engine/monitor.h"
#include "engine/terrain_gen.h"
#include "engine/vehicle.h"

namespace hapsim::engine {

namespace {

constexpr double kGravity = 9.81;
constexpr double kPlateHalf = 20.0;  // the plate: 40 x 40 m
constexpr double kPlateThickness = 0.5;
constexpr double kChockGap = 0.002;  // chock rail clearance from the wheel (m)
constexpr double kSettleS = 1.0;     // standing still before the tilt starts (s)
// the triangle plate: a flat square this wide (m; the incline rig drives ~3 m) of 0.1 m cells
constexpr double kTrianglePlateSize = 16.0;
constexpr double kTrianglePlateCell = 0.1;

WorldDef rigWorld(const RigGround& g) {
  WorldDef w;
  w.wheel_contact = g.wheel_contact;
  return w;
}

struct Rig {
  Terrain plate_terrain;  // the triangle plate, when used (outlives the world)
  World world;
  Rig(double friction, const RigGround& ground) : world(rigWorld(ground)) {
    if (ground.triangles) {
      TerrainGenOptions flat;
      flat.kind = "flat";
      flat.size = kTrianglePlateSize;
      flat.resolution = kTrianglePlateCell;
      plate_terrain = generateTerrain(flat);
      plate_terrain.friction = friction;
      world.setTerrain(plate_terrain);
      return;
    }
    Eigen::Isometry3d plate = Eigen::Isometry3d::Identity();
    plate.translation() = Eigen::Vector3d(0, 0, -kPlateThickness);
    world.addStaticBox({kPlateHalf, kPlateHalf, kPlateThickness}, plate, friction);
  }
  void rail(const Eigen::Vector3d& center, const Eigen::Vector3d& half, double friction) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = center;
    world.addStaticBox(half, pose, friction);
  }
  void step(Vehicle& v) {
    v.preStep();
    world.step();
  }
};

// gravity tilted by `deg` about the axis `axis` (0 = about x: side slope falling to -y;
// 1 = about y: slope falling to -x)
Eigen::Vector3d tiltedGravity(int axis, double deg) {
  const double a = deg * kDegToRad;
  return axis == 0 ? Eigen::Vector3d(0, -kGravity * std::sin(a), -kGravity * std::cos(a))
                   : Eigen::Vector3d(-kGravity * std::sin(a), 0, -kGravity * std::cos(a));
}

TiltResult tilt(const VehicleDef& vdef, const TiltTableDef& def, int axis) {
  Rig rig(def.table_friction, def.ground);
  const double r = vdef.wheel_radius, h = def.chock_height;
  if (vdef.wheel_shape == WheelShape::kSphere) {
    // no chock: a rail would touch the sphere above the ground and move the tip axis outwards;
    // the plate's friction holds the vehicle instead (check the slide angle atan(μ) > tip angle)
  } else if (axis == 0) {
    // rail along the right (downhill) wheels' outer faces
    const double y = -(vdef.track / 2 + vdef.wheel_width / 2 + kChockGap + h / 2);
    rig.rail({0, y, h / 2}, {vdef.wheelbase, h / 2, h / 2}, def.table_friction);
  } else {
    // rail behind the rear (downhill) wheels, touching the tread
    const double x =
        -(vdef.wheelbase / 2 + std::sqrt(r * r - (r - h) * (r - h)) + kChockGap + h / 2);
    rig.rail({x, 0, h / 2}, {h / 2, vdef.track, h / 2}, def.table_friction);
  }
  Vehicle v(rig.world, vdef, Eigen::Isometry3d::Identity());
  Monitor monitor;
  v.brake();
  const double dt = rig.world.dt();
  for (double t = 0; t < kSettleS; t += dt) rig.step(v);

  TiltResult res;
  const double weight = vdef.mass * kGravity;
  // uphill wheels: left (0, 2) for the side slope, front (0, 1) nose-up
  const int up_a = 0, up_b = axis == 0 ? 2 : 1;
  double angle = 0, lift_angle = -1;
  while (angle < def.max_deg) {
    angle += (angle < def.start_slow_deg ? def.fast_rate_deg_s : def.rate_deg_s) * dt;
    rig.world.setGravity(tiltedGravity(axis, angle));
    rig.step(v);
    const VehicleSample& s = monitor.update(rig.world, v);
    const bool lifted = s.wheel_load[up_a] + s.wheel_load[up_b] < def.lift_load_fraction * weight;
    if (!lifted)
      lift_angle = -1;
    else if (lift_angle < 0)
      lift_angle = angle;
    const double off_plate = std::abs(axis == 0 ? s.roll : s.pitch) / kDegToRad;
    if (off_plate > def.tipped_roll_deg) {
      res.tipped = true;
      res.tip_deg = angle;
      res.lift_deg = lift_angle >= 0 ? lift_angle : angle;
      return res;
    }
  }
  return res;
}

}  // namespace

TiltResult tiltLateral(const VehicleDef& vehicle, const TiltTableDef& def) {
  return tilt(vehicle, def, 0);
}
TiltResult tiltPitch(const VehicleDef& vehicle, const TiltTableDef& def) {
  return tilt(vehicle, def, 1);
}

bool climbs(const VehicleDef& vdef, double mu, double grade_deg, const InclineDef& def) {
  Rig rig(def.ground_friction, def.ground);
  VehicleDef d = vdef;
  d.wheel_friction = mu;
  rig.world.setGravity(tiltedGravity(1, grade_deg));  // +x is uphill
  Vehicle v(rig.world, d, Eigen::Isometry3d::Identity());
  Monitor monitor;
  const double dt = rig.world.dt();
  double x_from = 0;
  double command = 0;  // ramped, as a driver would: a speed step flips a vehicle on a steep grade
  for (double t = 0; t < def.measure_to_s; t += dt) {
    if (t < def.measure_from_s && t + dt >= def.measure_from_s)
      x_from = v.basePose().translation().x();
    command = std::min(def.command_speed, command + def.command_accel * dt);
    v.setCommand({command, 0});
    rig.step(v);
    monitor.update(rig.world, v);
    if (monitor.outcome()) return false;  // flipped over
  }
  const double speed =
      (v.basePose().translation().x() - x_from) / (def.measure_to_s - def.measure_from_s);
  return speed >= def.climb_fraction * def.command_speed;
}

double maxClimbDeg(const VehicleDef& vehicle, double mu, const InclineDef& def) {
  double lo = 0, hi = def.max_deg;
  if (climbs(vehicle, mu, hi, def)) return hi;
  while (hi - lo > def.resolution_deg) {
    const double mid = 0.5 * (lo + hi);
    (climbs(vehicle, mu, mid, def) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace hapsim::engine
