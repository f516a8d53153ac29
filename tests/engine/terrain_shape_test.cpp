// Bullet collision for terrains: heightfield vs BVH mesh agreement, groundHeight, the internal-edge
// fix, and obstacles placed by pose.

#include <gtest/gtest.h>

#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <memory>

#include "engine/terrain_gen.h"
#include "engine/terrain_io.h"
#include "engine/terrain_shape.h"

using namespace hapsim::engine;

namespace {

// a bare dynamics world for one test
struct BulletWorld {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  BulletWorld() { world.setGravity(btVector3(0, 0, -9.81)); }
};

// z of the first static hit of a vertical ray at (x, y); NaN on a miss
double rayDown(btDiscreteDynamicsWorld& w, double x, double y) {
  const btVector3 from(x, y, 100), to(x, y, -100);
  btCollisionWorld::ClosestRayResultCallback cb(from, to);
  cb.m_collisionFilterMask = btBroadphaseProxy::StaticFilter;
  w.rayTest(from, to, cb);
  return cb.hasHit() ? cb.m_hitPointWorld.z() : std::nan("");
}

Terrain gen(const std::string& kind, double resolution = 0) {
  TerrainGenOptions o;
  o.kind = kind;
  if (resolution > 0) o.resolution = resolution;
  return generateTerrain(o);
}

// deterministic points inside a grid (a small LCG; only spread matters)
struct Points {
  uint64_t s = 12345;
  double next() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) * 0x1.0p-53;
  }
};

// speed and spin after a frictionless box slid for `seconds` on `t`
struct Slide {
  double speed, spin;
};
Slide slideBox(const Terrain& t, const TerrainCollisionOptions& opt, double seconds) {
  BulletWorld w;
  TerrainCollision tc(t, opt);
  tc.addTo(w.world);
  const double half = 0.25;
  btBoxShape box(btVector3(half, half, half));
  btVector3 inertia;
  box.calculateLocalInertia(1.0, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(1.0, nullptr, &box, inertia);
  info.m_startWorldTransform.setOrigin(btVector3(-3.0, -1.0, half));
  info.m_friction = 0;
  btRigidBody body(info);
  body.setActivationState(DISABLE_DEACTIVATION);
  const btVector3 v0 = btVector3(3.0, 0.9, 0);  // crosses both grid lines and quad diagonals
  body.setLinearVelocity(v0);
  w.world.addRigidBody(&body);
  const double dt = 1.0 / 240.0;
  for (int i = 0; i < static_cast<int>(seconds / dt); ++i) w.world.stepSimulation(dt, 0, dt);
  const Slide out{body.getLinearVelocity().length() / v0.length(),
                  body.getAngularVelocity().length()};
  w.world.removeRigidBody(&body);
  tc.removeFrom(w.world);
  return out;
}

}  // namespace

TEST(TerrainShape, HeightfieldAgreesWithMeshOnVerticalRays) {
  const Terrain t = gen("hills");
  TerrainCollision hf(t);
  TerrainCollisionOptions mesh_opt;
  mesh_opt.force_mesh = true;
  TerrainCollision mesh(t, mesh_opt);
  ASSERT_TRUE(hf.isHeightfield());
  ASSERT_FALSE(mesh.isHeightfield());
  BulletWorld a, b;
  hf.addTo(a.world);
  mesh.addTo(b.world);
  const HeightGrid& g = *t.grid;
  Points p;
  double worst_shapes = 0, worst_exact = 0;
  for (int i = 0; i < 5000; ++i) {
    const double x = g.origin.x() + p.next() * (g.nx - 1) * g.dx;
    const double y = g.origin.y() + p.next() * (g.ny - 1) * g.dy;
    const double za = rayDown(a.world, x, y), zb = rayDown(b.world, x, y);
    ASSERT_FALSE(std::isnan(za) || std::isnan(zb)) << x << ", " << y;
    worst_shapes = std::max(worst_shapes, std::abs(za - zb));
    worst_exact = std::max(worst_exact, std::abs(za - groundHeight(t, x, y)));
  }
  // float vertices at |x| ~ 16 m: rays agree to tens of micrometres; a wrong quad diagonal or
  // a missing height offset shows up as millimetres to metres
  EXPECT_LT(worst_shapes, 1e-4);
  EXPECT_LT(worst_exact, 1e-4);
  hf.removeFrom(a.world);
  mesh.removeFrom(b.world);
}

TEST(TerrainShape, HeightfieldAgreesWithMeshOnObliqueRays) {
  // LiDAR-like rays: 0.5 m above the ground, 1–30 deg down, 30 m long, any heading
  const Terrain t = gen("hills");
  TerrainCollision hf(t);
  TerrainCollisionOptions mesh_opt;
  mesh_opt.force_mesh = true;
  TerrainCollision mesh(t, mesh_opt);
  BulletWorld a, b;
  hf.addTo(a.world);
  mesh.addTo(b.world);
  Points p;
  int hits = 0, disagree = 0;
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const double x = -14 + 28 * p.next(), y = -14 + 28 * p.next();
    const double yaw = 2 * M_PI * p.next(), down = 0.02 + 0.5 * p.next(), len = 30;
    const btVector3 from(x, y, groundHeight(t, x, y) + 0.5);
    const btVector3 to = from + len * btVector3(std::cos(down) * std::cos(yaw),
                                                std::cos(down) * std::sin(yaw), -std::sin(down));
    btCollisionWorld::ClosestRayResultCallback ra(from, to), rb(from, to);
    a.world.rayTest(from, to, ra);
    b.world.rayTest(from, to, rb);
    if (ra.hasHit() != rb.hasHit()) {
      ++disagree;
      continue;
    }
    if (!ra.hasHit()) continue;
    ++hits;
    worst =
        std::max(worst, static_cast<double>((ra.m_hitPointWorld - rb.m_hitPointWorld).length()));
  }
  EXPECT_EQ(disagree, 0);
  EXPECT_GT(hits, 1500);
  EXPECT_LT(worst, 1e-3);
  hf.removeFrom(a.world);
  mesh.removeFrom(b.world);
}

TEST(TerrainShape, GroundHeightOnAMeshMatchesRays) {
  Terrain t = gen("hills", 0.5);
  t.grid.reset();  // take the triangle path
  TerrainCollision mesh(t);
  ASSERT_FALSE(mesh.isHeightfield());
  BulletWorld w;
  mesh.addTo(w.world);
  Points p;
  for (int i = 0; i < 200; ++i) {
    const double x = -16 + 32 * p.next(), y = -16 + 32 * p.next();
    EXPECT_NEAR(groundHeight(t, x, y), rayDown(w.world, x, y), 1e-4);
  }
  EXPECT_TRUE(std::isnan(groundHeight(t, 100, 0)));
  mesh.removeFrom(w.world);
}

TEST(TerrainShape, InternalEdgeFixKeepsAFrictionlessBoxSliding) {
  Terrain t = gen("flat");  // 10 m square, 0.1 m grid
  t.friction = 0;
  for (const bool force_mesh : {false, true}) {
    SCOPED_TRACE(force_mesh ? "bvh mesh" : "heightfield");
    TerrainCollisionOptions opt;
    opt.force_mesh = force_mesh;
    const Slide fixed = slideBox(t, opt, 1.0);
    EXPECT_GT(fixed.speed, 0.99);
    EXPECT_LT(fixed.spin, 0.05);
    // without the fix the same slide catches on internal edges (the reason the fix exists)
    opt.internal_edges = false;
    const Slide raw = slideBox(t, opt, 1.0);
    EXPECT_TRUE(raw.speed < 0.95 || raw.spin > 0.5)
        << "speed ratio " << raw.speed << ", spin " << raw.spin;
  }
}

TEST(TerrainShape, ObstaclesArePlacedByPose) {
  const Terrain t = gen("forest");
  TerrainCollision tc(t);
  EXPECT_EQ(tc.obstacleCount(), static_cast<int>(t.obstacles.size()));
  BulletWorld w;
  tc.addTo(w.world);
  for (const auto& ob : t.obstacles) {
    double top = -1e9;
    for (const auto& v : ob.mesh.vertices) top = std::max(top, (ob.pose * v.cast<double>()).z());
    const Eigen::Vector3d c = ob.pose.translation();
    // exact on triangles up to float rounding of the 200 m ray (~1e-5 m)
    EXPECT_NEAR(rayDown(w.world, c.x(), c.y()), top, 1e-4) << ob.name;
  }
  tc.removeFrom(w.world);
}

TEST(TerrainShape, BoxComesToRestOnARock) {
  const Terrain t = gen("forest");
  const Obstacle* rock = nullptr;
  for (const auto& ob : t.obstacles)
    if (ob.name.rfind("rock", 0) == 0) rock = &ob;
  ASSERT_NE(rock, nullptr);
  double top = -1e9;
  for (const auto& v : rock->mesh.vertices)
    top = std::max(top, (rock->pose * v.cast<double>()).z());
  TerrainCollision tc(t);
  BulletWorld w;
  tc.addTo(w.world);
  const double half = 0.05;
  btBoxShape box(btVector3(half, half, half));
  btVector3 inertia;
  box.calculateLocalInertia(0.5, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(0.5, nullptr, &box, inertia);
  const Eigen::Vector3d c = rock->pose.translation();
  info.m_startWorldTransform.setOrigin(btVector3(c.x(), c.y(), top + 0.5));
  btRigidBody body(info);
  w.world.addRigidBody(&body);
  for (int i = 0; i < 480; ++i) w.world.stepSimulation(1.0 / 240, 0, 1.0 / 240);
  EXPECT_NEAR(body.getWorldTransform().getOrigin().z(), top + half, 0.01);
  w.world.removeRigidBody(&body);
  tc.removeFrom(w.world);
}

// Bullet's quantized BVH numbers at most 2^21 triangles in a part: a mesh past that is split
// into parts, and a ray still finds the last triangle at its height (one indexed past 2^21 in a
// single part corrupts the part number and crashes the query)
TEST(TerrainShape, MeshPastBulletsPartLimitIsSplitIntoParts) {
  HeightGrid g;
  g.nx = 1025;
  g.ny = 1026;  // 2 * 1024 * 1025 = 2,099,200 triangles > 2^21 = 2,097,152
  g.dx = g.dy = 0.1;
  g.z.resize(static_cast<size_t>(g.nx) * g.ny);
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix)
      g.z[static_cast<size_t>(iy) * g.nx + ix] = 0.01f * static_cast<float>(iy);
  Terrain t;
  t.ground = gridMesh(g);
  ASSERT_GT(t.ground.triangles.size(), size_t{1} << 21);
  TerrainCollisionOptions opt;
  opt.force_mesh = true;
  opt.internal_edges = false;  // not under test; its per-triangle queries take long
  BulletWorld w;
  TerrainCollision tc(t, opt);
  tc.addTo(w.world);
  const auto& mesh = *static_cast<btBvhTriangleMeshShape*>(tc.ground().getCollisionShape());
  EXPECT_EQ(mesh.getMeshInterface()->getNumSubParts(), 2);
  // the first triangle's quad, and the last one's (in the second part)
  EXPECT_NEAR(rayDown(w.world, 0.05, 0.02), 0.01 * 0.2, 1e-4);
  const double y_last = (g.ny - 1) * g.dy - 0.02;
  EXPECT_NEAR(rayDown(w.world, (g.nx - 1) * g.dx - 0.05, y_last), 0.1 * y_last, 1e-3);
  tc.removeFrom(w.world);
}
