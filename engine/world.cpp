#include "engine/world.h"

#include "engine/terrain.h"
#include "engine/terrain_shape.h"
#include "engine/wheel_contact.h"

namespace hapsim::engine {

// Bullet's GJK stays the default until the analytic contact has matched it on the ground-truth
// rigs and the robustness sweep (docs/performance.md)
WheelContact defaultWheelContact() { return WheelContact::kGjk; }

World::World(const WorldDef& def) : def_(def) {
  config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
  if (def_.wheel_contact == WheelContact::kAnalytic)
    wheel_contact_ = useAnalyticWheelContact(*dispatcher_, *config_, def_.wheel_ground_walk);
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
  dynamics_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                        solver_.get(), config_.get());
  btContactSolverInfo& info = dynamics_->getSolverInfo();
  info.m_numIterations = def_.solver_iterations;
  // two friction directions per contact: without it a vehicle creeps sideways on side slopes
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  setGravity(def_.gravity);
}

World::~World() {
  // constraints and bodies first, while the shapes they reference are alive
  for (int i = dynamics_->getNumConstraints() - 1; i >= 0; --i)
    dynamics_->removeConstraint(dynamics_->getConstraint(i));
  for (int i = dynamics_->getNumCollisionObjects() - 1; i >= 0; --i)
    dynamics_->removeCollisionObject(dynamics_->getCollisionObjectArray()[i]);
  dynamics_.reset();
  owned_.clear();
}

void World::setTerrain(const Terrain& terrain) { setTerrain(terrain, TerrainCollisionOptions{}); }

void World::setTerrain(const Terrain& terrain, const TerrainCollisionOptions& options) {
  if (terrain_collision_) terrain_collision_->removeFrom(*dynamics_);
  terrain_ = &terrain;
  terrain_collision_ = std::make_unique<TerrainCollision>(terrain, options);
  terrain_collision_->addTo(*dynamics_);
}

btRigidBody* World::addStaticBox(const Eigen::Vector3d& half_extents, const Eigen::Isometry3d& pose,
                                 double friction) {
  auto* shape = own(std::make_unique<btBoxShape>(toBt(half_extents)));
  btRigidBody::btRigidBodyConstructionInfo ci(0.0, nullptr, shape);
  ci.m_startWorldTransform = toBt(pose);
  ci.m_friction = btScalar(friction);
  ci.m_rollingFriction = 0;  // combined rolling friction is rf_a*f_b + rf_b*f_a: keep ground at 0
  auto* body = own(std::make_unique<btRigidBody>(ci));
  dynamics_->addRigidBody(body);
  return body;
}

void World::step() {
  const auto dt = btScalar(def_.dt);
  dynamics_->stepSimulation(dt, 1, dt);
  ++steps_;
}

void World::setGravity(const Eigen::Vector3d& g) { dynamics_->setGravity(toBt(g)); }

Eigen::Vector3d World::gravity() const { return toEigen(dynamics_->getGravity()); }

btTransform toBt(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.rotation());
  return btTransform(
      btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())),
      toBt(Eigen::Vector3d(pose.translation())));
}

Eigen::Isometry3d toEigen(const btTransform& t) {
  const btQuaternion q = t.getRotation();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  pose.translation() = toEigen(t.getOrigin());
  return pose;
}

}  // namespace hapsim::engine
