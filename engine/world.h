#pragma once
// World: one Bullet dynamics world at a fixed time step, with its static geometry.
//
// A fresh World per run keeps runs bit-identical (docs/determinism.md). Time is simulated:
// step() advances exactly dt.

#include <btBulletDynamicsCommon.h>

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "engine/vehicle_def.h"

namespace hapsim::engine {

struct Terrain;
struct TerrainCollisionOptions;
class TerrainCollision;

struct WheelContactFuncs;

/// The wheel contact a WorldDef starts with (docs/performance.md says why).
WheelContact defaultWheelContact();

struct WorldDef {
  double dt = 1.0 / 240.0;                   // fixed physics step (s)
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  // (m/s^2)
  int solver_iterations = 10;                // sequential-impulse iterations per step
  WheelContact wheel_contact = defaultWheelContact();
  /// With the analytic contact: walk a ground's triangles in one algorithm (true), or let
  /// Bullet's convex-concave algorithm dispatch one algorithm per triangle (false, slower; the
  /// same contacts, kept for comparison).
  bool wheel_ground_walk = true;
};

class World {
 public:
  explicit World(const WorldDef& def = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Adds the terrain's ground and obstacles as static collision objects (a heightfield when the
  /// ground is a grid, unless the options force a mesh). The terrain must outlive the world.
  void setTerrain(const Terrain& terrain);
  void setTerrain(const Terrain& terrain, const TerrainCollisionOptions& options);
  /// The terrain's collision objects, or null before setTerrain().
  const TerrainCollision* terrainCollision() const { return terrain_collision_.get(); }
  /// The terrain set with setTerrain(), or null.
  const Terrain* terrain() const { return terrain_; }

  /// Adds a static box (half extents in m) at a pose; returns its body (owned by the world).
  btRigidBody* addStaticBox(const Eigen::Vector3d& half_extents, const Eigen::Isometry3d& pose,
                            double friction);

  /// Advances the simulation by one fixed step.
  void step();
  /// Simulated time (s) = steps * dt.
  double time() const { return static_cast<double>(steps_) * def_.dt; }
  long steps() const { return steps_; }
  double dt() const { return def_.dt; }
  WheelContact wheelContact() const { return def_.wheel_contact; }

  void setGravity(const Eigen::Vector3d& g);
  Eigen::Vector3d gravity() const;

  btDiscreteDynamicsWorld& bullet() { return *dynamics_; }
  const btDiscreteDynamicsWorld& bullet() const { return *dynamics_; }

  /// Keeps an object alive for the world's lifetime (bodies, shapes, constraints it references).
  template <class T>
  T* own(std::unique_ptr<T> p) {
    T* raw = p.get();
    owned_.push_back(std::shared_ptr<void>(std::move(p)));
    return raw;
  }

 private:
  WorldDef def_;
  long steps_ = 0;
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> dynamics_;
  std::unique_ptr<WheelContactFuncs> wheel_contact_;  // registered on dispatcher_ when analytic
  std::vector<std::shared_ptr<void>> owned_;          // destroyed after the dynamics world
  std::unique_ptr<TerrainCollision> terrain_collision_;
  const Terrain* terrain_ = nullptr;
};

/// Bullet <-> Eigen conversions.
inline btVector3 toBt(const Eigen::Vector3d& v) {
  return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z()));
}
inline Eigen::Vector3d toEigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btTransform toBt(const Eigen::Isometry3d& pose);
Eigen::Isometry3d toEigen(const btTransform& t);

}  // namespace hapsim::engine
