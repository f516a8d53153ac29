#include "engine/vehicle_sim.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/hash.h"
#include "core/input_error.h"
#include "engine/terrain_stats.h"

namespace hapsim::engine {

namespace {

// the vehicle starts this far above the highest ground point under its wheels (m)
constexpr double kSpawnDrop = 0.02;

void hashBody(Fnv1a& h, const btRigidBody& b) {
  const btTransform& t = b.getWorldTransform();
  const btVector3 p = t.getOrigin(), v = b.getLinearVelocity(), w = b.getAngularVelocity();
  const btQuaternion q = t.getRotation();
  const btScalar values[] = {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w(),
                             v.x(), v.y(), v.z(), w.x(), w.y(), w.z()};
  h.bytes(values, sizeof values);
}

// a vehicle that names its wheel contact overrides the world's
WorldDef withWheelContact(WorldDef world, const VehicleDef& vehicle) {
  if (vehicle.wheel_contact) world.wheel_contact = *vehicle.wheel_contact;
  return world;
}

}  // namespace

Eigen::Isometry3d placeOnGround(const Terrain& terrain, const VehicleDef& v, const StartPose& s) {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = Eigen::AngleAxisd(s.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  base.translation() = Eigen::Vector3d(s.x, s.y, 0);
  double z = -INFINITY;
  // the wheel contact points and the centre
  for (double fx : {-0.5, 0.0, 0.5})
    for (double fy : {-0.5, 0.0, 0.5}) {
      const Eigen::Vector3d p = base * Eigen::Vector3d(fx * v.wheelbase, fy * v.track, 0);
      const double h = groundHeight(terrain, p.x(), p.y());
      if (std::isnan(h)) {
        throw InputError("start (" + std::to_string(s.x) + ", " + std::to_string(s.y) +
                         "): the vehicle does not fit on the terrain there (expected a start "
                         "inside the ground's extent)");
      }
      z = std::max(z, h);
    }
  base.translation().z() = z;
  return base;
}

Eigen::Isometry3d restingPose(const Terrain& terrain, const VehicleDef& v, const StartPose& s) {
  const Eigen::Vector2d c(s.x, s.y), fwd(std::cos(s.yaw), std::sin(s.yaw)), left(-fwd.y(), fwd.x());
  // the wheel contact points and the centre, as placeOnGround samples them
  std::vector<Eigen::Vector3d> pts;
  for (double fx : {-0.5, 0.0, 0.5})
    for (double fy : {-0.5, 0.0, 0.5}) {
      const Eigen::Vector2d p = c + fx * v.wheelbase * fwd + fy * v.track * left;
      const double h = groundHeight(terrain, p.x(), p.y());
      if (std::isnan(h))
        throw InputError("start (" + std::to_string(s.x) + ", " + std::to_string(s.y) +
                         "): the vehicle does not fit on the terrain there (expected a start "
                         "inside the ground's extent)");
      pts.emplace_back(p.x() - c.x(), p.y() - c.y(), h);
    }
  // z = z0 + gx x + gy y by least squares (x, y relative to the centre)
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : pts) {
    const Eigen::Vector3d row(1.0, p.x(), p.y());
    a += row * row.transpose();
    rhs += row * p.z();
  }
  const Eigen::Vector3d k = a.ldlt().solve(rhs);
  double lift = 0;  // raise the plane until every sample is on or below it
  for (const Eigen::Vector3d& p : pts)
    lift = std::max(lift, p.z() - (k[0] + k[1] * p.x() + k[2] * p.y()));
  const Eigen::Vector3d up = Eigen::Vector3d(-k[1], -k[2], 1.0).normalized();
  Eigen::Vector3d x(fwd.x(), fwd.y(), 0.0);
  x = (x - x.dot(up) * up).normalized();
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear().col(0) = x;
  base.linear().col(1) = up.cross(x);
  base.linear().col(2) = up;
  base.translation() = Eigen::Vector3d(s.x, s.y, k[0] + lift);
  return base;
}

VehicleSim::VehicleSim(const Terrain& terrain, const VehicleDef& vehicle, const StartPose& start,
                       const WorldDef& world, const TerrainCollisionOptions& collision,
                       const MonitorDef& monitor)
    : VehicleSim(terrain, vehicle, placeOnGround(terrain, vehicle, start), world, collision,
                 monitor) {}

VehicleSim::VehicleSim(const Terrain& terrain, const VehicleDef& vehicle,
                       const Eigen::Isometry3d& base, const WorldDef& world,
                       const TerrainCollisionOptions& collision, const MonitorDef& monitor)
    : world_(withWheelContact(world, vehicle)), monitor_(monitor) {
  world_.setTerrain(terrain, collision);
  vehicle_ = std::make_unique<Vehicle>(world_, vehicle, base, kSpawnDrop);
  const TerrainStats st = terrainStats(terrain);
  monitor_.setBounds({st.min_xy.x(), st.min_xy.y(), st.z_min},
                     {st.max_xy.x(), st.max_xy.y(), st.z_max});
  monitor_.update(world_, *vehicle_);  // so monitor().last() is the start pose before any step
}

void VehicleSim::step() {
  vehicle_->preStep();
  world_.step();
  monitor_.update(world_, *vehicle_);
}

void VehicleSim::run(double seconds) {
  const long n = std::lround(seconds / world_.dt());
  for (long i = 0; i < n && !monitor_.outcome(); ++i) step();
}

uint64_t VehicleSim::stateHash() const {
  Fnv1a h;
  hashBody(h, *vehicle_->chassis());
  for (int i = 0; i < Vehicle::kWheels; ++i) hashBody(h, *vehicle_->wheel(i));
  return h.digest();
}

}  // namespace hapsim::engine
