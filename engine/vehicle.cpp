#include "engine/vehicle.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/input_error.h"
#include "core/units.h"
#include "engine/wheel_contact.h"

namespace hapsim::engine {

namespace {

// gap between the chassis body and the inner wheel faces (m)
constexpr double kBodyWheelGap = 0.01;
// Bullet's hinge motor on our axle convention drives the wheel backwards for a positive target
// (checked by the "drives forward" test), so wheel speeds are negated at the motor.
constexpr double kMotorSign = -1.0;
// continuous collision for the wheels, as a fraction of the wheel radius
constexpr double kCcdFraction = 0.5;
// collision margin of the wheel shapes (m)
constexpr double kWheelMargin = 0.005;

btVector3 bt(double x, double y, double z) {
  return btVector3(btScalar(x), btScalar(y), btScalar(z));
}

}  // namespace

void validate(const VehicleDef& d, const std::string& where) {
  auto fail = [&](const char* field, double value, const char* expected) {
    char num[32];
    std::snprintf(num, sizeof num, "%g", value);
    throw InputError(where + "." + field + " = " + num + ": expected " + expected);
  };
  auto positive = [&](const char* field, double v) {
    if (!(v > 0) || !std::isfinite(v)) fail(field, v, "a finite value > 0");
  };
  positive("mass", d.mass);
  positive("wheel_mass", d.wheel_mass);
  if (!(4 * d.wheel_mass < d.mass)) fail("wheel_mass", d.wheel_mass, "4 x wheel_mass < mass");
  positive("length", d.length);
  positive("width", d.width);
  positive("height", d.height);
  positive("wheelbase", d.wheelbase);
  positive("track", d.track);
  positive("wheel_radius", d.wheel_radius);
  positive("wheel_width", d.wheel_width);
  positive("com_height", d.com_height);
  positive("motor_torque_max", d.motor_torque_max);
  positive("speed_max", d.speed_max);
  positive("yaw_rate_max", d.yaw_rate_max);
  if (!(d.wheel_friction >= 0) || !std::isfinite(d.wheel_friction))
    fail("wheel_friction", d.wheel_friction, "a finite value >= 0");
  if (!(d.ground_clearance > 0 && d.ground_clearance < d.height))
    fail("ground_clearance", d.ground_clearance, "0 < ground_clearance < height");
  if (!(d.track > d.wheel_width + 2 * kBodyWheelGap))
    fail("track", d.track, "track > wheel_width + 0.02 (room for the body between the wheels)");
  if (!(d.wheelbase >= 2 * d.wheel_radius))
    fail("wheelbase", d.wheelbase, "wheelbase >= 2 x wheel_radius (wheels must not overlap)");
  if (!(d.com_height > d.wheel_radius * 0.5 && d.com_height < d.height))
    fail("com_height", d.com_height, "wheel_radius/2 < com_height < height");
  if (!(std::abs(d.com_x) < d.wheelbase / 2)) fail("com_x", d.com_x, "|com_x| < wheelbase/2");
  if (d.axle == Axle::kSuspended) {
    positive("suspension_travel", d.suspension_travel);
    positive("suspension_stiffness", d.suspension_stiffness);
    if (!(d.suspension_damping >= 0)) fail("suspension_damping", d.suspension_damping, ">= 0");
  }
}

VehicleStatics computeStatics(const VehicleDef& d, double g) {
  VehicleStatics s;
  // a cylinder tips about its outer tread edge, a sphere about the point under its centre
  s.lateral_lever =
      d.track / 2 + (d.wheel_shape == WheelShape::kCylinder ? d.wheel_width / 2 : 0.0);
  s.tip_deg = radToDeg(std::atan(s.lateral_lever / d.com_height));
  s.rear_lever = d.wheelbase / 2 + d.com_x;
  s.pitch_over_deg = radToDeg(std::atan(s.rear_lever / d.com_height));
  const double ratio = 4 * d.motor_torque_max / (d.wheel_radius * d.mass * g);
  s.torque_climb_deg = ratio >= 1 ? 90.0 : radToDeg(std::asin(ratio));
  return s;
}

Vehicle::Vehicle(World& world, const VehicleDef& def, const Eigen::Isometry3d& base_pose,
                 double drop_m)
    : world_(world), def_(def) {
  validate(def_, "vehicle");
  const double r = def_.wheel_radius;
  const double chassis_mass = def_.mass - 4 * def_.wheel_mass;
  // place the chassis CoM so the whole vehicle's CoM sits at com_height
  chassis_com_height_ = (def_.mass * def_.com_height - 4 * def_.wheel_mass * r) / chassis_mass;
  const double com_x_chassis = def_.mass * def_.com_x / chassis_mass;

  // chassis: a box between the wheels, from ground_clearance to height, offset from its CoM
  const double body_width = def_.track - def_.wheel_width - 2 * kBodyWheelGap;
  const double body_height = def_.height - def_.ground_clearance;
  const btVector3 half = bt(def_.length / 2, body_width / 2, body_height / 2);
  const btVector3 box_offset =
      bt(-com_x_chassis, 0, def_.ground_clearance + body_height / 2 - chassis_com_height_);
  auto* box = world_.own(std::make_unique<btBoxShape>(half));
  auto* compound = world_.own(std::make_unique<btCompoundShape>());
  compound->addChildShape(btTransform(btQuaternion::getIdentity(), box_offset), box);
  btVector3 inertia;
  box->calculateLocalInertia(btScalar(chassis_mass), inertia);
  // parallel-axis terms for the box centre's offset from the CoM
  const double dx = box_offset.x(), dz = box_offset.z();
  inertia += bt(chassis_mass * dz * dz, chassis_mass * (dx * dx + dz * dz), chassis_mass * dx * dx);

  const btTransform base = toBt(base_pose);
  const double lift = drop_m;
  btRigidBody::btRigidBodyConstructionInfo cci(btScalar(chassis_mass), nullptr, compound, inertia);
  cci.m_startWorldTransform = base * btTransform(btQuaternion::getIdentity(),
                                                 bt(com_x_chassis, 0, chassis_com_height_ + lift));
  cci.m_friction = 0.5;
  cci.m_rollingFriction = 0;
  chassis_ = world_.own(std::make_unique<btRigidBody>(cci));
  chassis_->setActivationState(DISABLE_DEACTIVATION);
  world_.bullet().addRigidBody(chassis_);

  // wheels: cylinders (axis = local y, the axle) or spheres
  btCollisionShape* wheel_shape = nullptr;
  if (def_.wheel_shape == WheelShape::kCylinder) {
    const btVector3 wheel_half = bt(r, def_.wheel_width / 2, r);
    wheel_shape = world_.own(world_.wheelContact() == WheelContact::kAnalytic
                                 ? makeTightWheelCylinder(wheel_half)
                                 : std::make_unique<btCylinderShape>(wheel_half));
  } else {
    wheel_shape = world_.own(std::make_unique<btSphereShape>(btScalar(r)));
  }
  // Bullet rounds convex edges by the margin (0.04 m by default), which moves a cylinder's tip
  // edge inwards; a thin margin keeps the tread edge where it is
  wheel_shape->setMargin(btScalar(kWheelMargin));
  btVector3 wheel_inertia;
  wheel_shape->calculateLocalInertia(btScalar(def_.wheel_mass), wheel_inertia);

  for (int i = 0; i < kWheels; ++i) {
    const Eigen::Vector3d mount = wheelMount(i);
    btRigidBody::btRigidBodyConstructionInfo wci(btScalar(def_.wheel_mass), nullptr, wheel_shape,
                                                 wheel_inertia);
    wci.m_startWorldTransform =
        base * btTransform(btQuaternion::getIdentity(), bt(mount.x(), mount.y(), mount.z() + lift));
    wci.m_friction = btScalar(def_.wheel_friction);
    wci.m_rollingFriction = 0;
    btRigidBody* w = world_.own(std::make_unique<btRigidBody>(wci));
    w->setActivationState(DISABLE_DEACTIVATION);
    w->setCcdMotionThreshold(btScalar(kCcdFraction * r));
    w->setCcdSweptSphereRadius(btScalar(kCcdFraction * r));
    world_.bullet().addRigidBody(w);
    wheels_[i] = w;

    // joint frame: the mount point in chassis coordinates
    const btVector3 pivot_in_chassis =
        bt(mount.x() - com_x_chassis, mount.y(), mount.z() - chassis_com_height_);
    if (def_.axle == Axle::kRigid) {
      auto* hinge = world_.own(
          std::make_unique<btHingeConstraint>(*chassis_, *w, pivot_in_chassis, btVector3(0, 0, 0),
                                              btVector3(0, 1, 0), btVector3(0, 1, 0)));
      joints_[i] = hinge;
    } else {
      btVector3 anchor = w->getWorldTransform().getOrigin();
      btVector3 up = base.getBasis() * btVector3(0, 0, 1);
      btVector3 axle = base.getBasis() * btVector3(0, 1, 0);
      auto* h2 = world_.own(std::make_unique<btHinge2Constraint>(*chassis_, *w, anchor, up, axle));
      h2->setLowerLimit(0);  // steering locked
      h2->setUpperLimit(0);
      h2->setLinearLowerLimit(bt(0, 0, -def_.suspension_travel));
      h2->setLinearUpperLimit(bt(0, 0, def_.suspension_travel));
      h2->enableSpring(2, true);
      h2->setStiffness(2, btScalar(def_.suspension_stiffness));
      h2->setDamping(2, btScalar(def_.suspension_damping));
      h2->setEquilibriumPoint(2, 0);
      h2->enableMotor(3, true);
      h2->setMaxMotorForce(3, btScalar(def_.motor_torque_max));
      h2->setTargetVelocity(3, 0);
      joints_[i] = h2;
    }
    world_.bullet().addConstraint(joints_[i], /*disableCollisionsBetweenLinkedBodies=*/true);
  }
  brake();
}

Eigen::Vector3d Vehicle::wheelMount(int i) const {
  const double x = (i < 2 ? 0.5 : -0.5) * def_.wheelbase;
  const double y = (i % 2 == 0 ? 0.5 : -0.5) * def_.track;
  return {x, y, def_.wheel_radius};
}

void Vehicle::brake() {
  applied_ = DriveCommand{};
  for (int i = 0; i < kWheels; ++i) setWheelSpeed(i, 0, def_.motor_torque_max);
}

void Vehicle::setCommand(const DriveCommand& command) {
  applied_.v = std::clamp(command.v, -def_.speed_max, def_.speed_max);
  applied_.omega = std::clamp(command.omega, -def_.yaw_rate_max, def_.yaw_rate_max);
}

void Vehicle::preStep() {
  // skid steer: each side's wheels turn at the speed of that side's track
  const double left = (applied_.v - applied_.omega * def_.track / 2) / def_.wheel_radius;
  const double right = (applied_.v + applied_.omega * def_.track / 2) / def_.wheel_radius;
  for (int i = 0; i < kWheels; ++i)
    setWheelSpeed(i, i % 2 == 0 ? left : right, def_.motor_torque_max);
}

void Vehicle::setWheelSpeed(int i, double omega, double torque_max) {
  const double target = kMotorSign * omega;
  if (def_.axle == Axle::kRigid) {
    // btHingeConstraint's motor limit is an impulse per step
    static_cast<btHingeConstraint*>(joints_[i])
        ->enableAngularMotor(true, btScalar(target), btScalar(torque_max * world_.dt()));
  } else {
    static_cast<btHinge2Constraint*>(joints_[i])->setTargetVelocity(3, btScalar(target));
  }
}

Eigen::Isometry3d Vehicle::chassisPose() const { return toEigen(chassis_->getWorldTransform()); }

Eigen::Isometry3d Vehicle::basePose() const {
  const double chassis_mass = def_.mass - 4 * def_.wheel_mass;
  const double com_x_chassis = def_.mass * def_.com_x / chassis_mass;
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  offset.translation() = Eigen::Vector3d(-com_x_chassis, 0, -chassis_com_height_);
  return chassisPose() * offset;
}

Eigen::Vector3d Vehicle::centerOfMass() const {
  Eigen::Vector3d sum =
      (def_.mass - 4 * def_.wheel_mass) * toEigen(chassis_->getCenterOfMassPosition());
  for (auto* w : wheels_) sum += def_.wheel_mass * toEigen(w->getCenterOfMassPosition());
  return sum / def_.mass;
}

Eigen::Vector3d Vehicle::linearVelocity() const { return toEigen(chassis_->getLinearVelocity()); }
Eigen::Vector3d Vehicle::angularVelocity() const { return toEigen(chassis_->getAngularVelocity()); }

double Vehicle::forwardSpeed() const { return linearVelocity().dot(chassisPose().linear().col(0)); }

int Vehicle::wheelIndex(const btCollisionObject* o) const {
  for (int i = 0; i < kWheels; ++i)
    if (wheels_[i] == o) return i;
  return -1;
}

}  // namespace hapsim::engine
