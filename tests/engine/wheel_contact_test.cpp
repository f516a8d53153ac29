// The analytic wheel-triangle contact: closed-form cases, the vehicle driving on it beside
// Bullet's GJK contact, the walk over a whole ground and the wheel's tight box.

#include "engine/wheel_contact.h"
#include "core/units.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "engine/terrain_gen.h"
#include "engine/terrain_shape.h"
#include "engine/vehicle_sim.h"

namespace hapsim::engine {
namespace {

constexpr double kR = 0.165, kH = 0.0585;

// a large triangle in the plane z = 0 around the origin
std::array<Eigen::Vector3d, 3> flatTriangle() {
  return {Eigen::Vector3d(-5, -5, 0), Eigen::Vector3d(5, -5, 0), Eigen::Vector3d(0, 5, 0)};
}

WheelGeometry wheelAt(double z, double roll_rad = 0) {
  WheelGeometry w;
  w.center = {0, 0, z};
  w.axis = {0, std::cos(roll_rad), std::sin(roll_rad)};
  w.radius = kR;
  w.half_width = kH;
  return w;
}

TEST(WheelContact, ALevelWheelOnAPlaneTouchesAtBothTreadEdges) {
  const WheelContacts c = wheelTriangleContacts(wheelAt(kR - 0.002), flatTriangle(), 0.005);
  ASSERT_FALSE(c.unsupported);
  ASSERT_EQ(c.count, 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(c.points[i].distance, -0.002, 1e-12);
    EXPECT_NEAR(c.points[i].normal.z(), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(c.points[i].on_ground.y()), kH, 1e-12);
    EXPECT_NEAR(c.points[i].on_ground.z(), 0.0, 1e-12);
  }
}

TEST(WheelContact, ARolledWheelTouchesAtItsLowerTreadEdgeOnly) {
  const double roll = degToRad(5);
  const double z = kR * std::cos(roll) + kH * std::sin(roll) - 0.001;  // lower edge 1 mm deep
  const WheelContacts c = wheelTriangleContacts(wheelAt(z, roll), flatTriangle(), 0.0);
  ASSERT_EQ(c.count, 1);
  EXPECT_NEAR(c.points[0].distance, -0.001, 1e-12);
  // the axle's +y end is raised, so the contact is under the -y tread edge
  EXPECT_NEAR(c.points[0].on_ground.y(), -kH * std::cos(roll) + kR * std::sin(roll), 1e-12);
}

TEST(WheelContact, AWheelAboveThePlaneHasNoContact) {
  EXPECT_EQ(wheelTriangleContacts(wheelAt(kR + 0.01), flatTriangle(), 0.005).count, 0);
  EXPECT_EQ(wheelTriangleContacts(wheelAt(kR + 0.004), flatTriangle(), 0.005).count, 2);
}

// the contacts of `w` with every triangle of `tris`, within `threshold`
std::vector<WheelContactPoint> allContacts(const WheelGeometry& w,
                                           const std::vector<std::array<Eigen::Vector3d, 3>>& tris,
                                           double threshold) {
  std::vector<WheelContactPoint> out;
  for (const auto& t : tris) {
    const WheelContacts c = wheelTriangleContacts(w, t, threshold);
    for (int i = 0; i < c.count; ++i) out.push_back(c.points[i]);
  }
  return out;
}

TEST(WheelContact, ALevelWheelAcrossTwoTrianglesOfAPlaneKeepsItsTwoTreadEnds) {
  // the plane z = 0 cut along y = 0.02, under the tread
  const std::vector<std::array<Eigen::Vector3d, 3>> tris = {
      {Eigen::Vector3d(-2, 0.02, 0), Eigen::Vector3d(2, 0.02, 0), Eigen::Vector3d(0, -2, 0)},
      {Eigen::Vector3d(-2, 0.02, 0), Eigen::Vector3d(2, 0.02, 0), Eigen::Vector3d(0, 2, 0)}};
  const auto c = allContacts(wheelAt(kR - 0.001), tris, 0.005);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(c[0].on_ground.y(), -kH, 1e-12);
  EXPECT_NEAR(c[1].on_ground.y(), kH, 1e-12);
}

TEST(WheelContact, ARidgeUnderTheTreadMiddleIsAContact) {
  // two faces falling 10 % away from a ridge along x at y = 0, z = 0
  const std::vector<std::array<Eigen::Vector3d, 3>> tris = {
      {Eigen::Vector3d(-2, 0, 0), Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(0, -2, -0.2)},
      {Eigen::Vector3d(-2, 0, 0), Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(0, 2, -0.2)}};
  const auto c = allContacts(wheelAt(kR - 0.001), tris, 0.0);
  ASSERT_FALSE(c.empty());
  double deepest = 1;
  for (const auto& p : c) deepest = std::min(deepest, p.distance);
  // the ridge point is the deepest, 1 mm into the wheel along each face's normal (the clip point
  // lies 0.1 mm past the ridge, where the tread line, 1 mm down, leaves the face's prism)
  EXPECT_NEAR(deepest, -0.001 / std::sqrt(1.01), 2e-5);
  bool at_ridge = false;
  for (const auto& p : c) at_ridge |= std::abs(p.on_ground.y()) < 1e-3 && p.distance < -5e-4;
  EXPECT_TRUE(at_ridge);
}

TEST(WheelContact, ACrestEdgeBesideTheTreadLineDentsTheCurvedTread) {
  // a triangle sloping down from its edge at x = 0.03, height 0: the tread line (x = 0) is not
  // over it, its edge is inside the wheel's curved surface
  const std::array<Eigen::Vector3d, 3> tri = {
      Eigen::Vector3d(0.03, -1, 0), Eigen::Vector3d(0.03, 1, 0), Eigen::Vector3d(1.0, 0, -0.5)};
  const double z = 0.16;
  const WheelContacts c = wheelTriangleContacts(wheelAt(z), tri, 0.005);
  ASSERT_EQ(c.count, 1);
  const double rho = std::hypot(0.03, z);
  EXPECT_NEAR(c.points[0].distance, rho - kR, 1e-12);
  EXPECT_NEAR(c.points[0].on_ground.x(), 0.03, 1e-12);
  EXPECT_NEAR(c.points[0].normal.x(), -0.03 / rho, 1e-12);
  EXPECT_NEAR(c.points[0].normal.z(), z / rho, 1e-12);
}

TEST(WheelContact, AWheelOnItsFlatSideIsLeftToTheGeneralAlgorithm) {
  WheelGeometry w = wheelAt(kH - 0.001);
  w.axis = {0, 0, 1};
  EXPECT_TRUE(wheelTriangleContacts(w, flatTriangle(), 0.005).unsupported);
}

// the default vehicle driven the same way with each contact model
struct Drive {
  double rest_z, distance, max_roll_deg;
};

Drive drive(WheelContact contact) {
  static const Terrain hills = generateTerrain({});
  WorldDef world;
  world.wheel_contact = contact;
  VehicleSim sim(hills, defaultScout2(), {0, 0, 0.4}, world);
  sim.run(1.0);
  const double rest_z = sim.vehicle().basePose().translation().z();
  const Eigen::Vector3d p0 = sim.vehicle().basePose().translation();
  for (int i = 0; i < 240 * 8; ++i) {
    sim.vehicle().setCommand({0.8, 0.2});
    sim.step();
  }
  EXPECT_FALSE(sim.monitor().outcome()) << sim.monitor().reason();
  return {rest_z, (sim.vehicle().basePose().translation() - p0).head<2>().norm(),
          radToDeg(sim.monitor().maxAbsRoll())};
}

TEST(WheelContact, TheVehicleRestsAndDrivesOnHillsAsWithGjk) {
  const Drive gjk = drive(WheelContact::kGjk), analytic = drive(WheelContact::kAnalytic);
  EXPECT_NEAR(analytic.rest_z, gjk.rest_z, 0.002);
  EXPECT_NEAR(analytic.distance, gjk.distance, 0.05 * gjk.distance);
  EXPECT_NEAR(analytic.max_roll_deg, gjk.max_roll_deg, 1.0);
}

// the walk over a ground's triangles in one algorithm makes the contacts Bullet's convex-concave
// algorithm makes with one analytic algorithm per triangle: the same run, bit for bit
uint64_t analyticRunHash(bool walk, bool mesh) {
  static const Terrain hills = generateTerrain({});
  WorldDef world;
  world.wheel_contact = WheelContact::kAnalytic;
  world.wheel_ground_walk = walk;
  TerrainCollisionOptions collision;
  collision.force_mesh = mesh;
  VehicleSim sim(hills, defaultScout2(), {0, 0, 0.4}, world, collision);
  for (int i = 0; i < 240 * 4; ++i) {
    sim.vehicle().setCommand({0.8, i < 480 ? 0.3 : -0.4});
    sim.step();
  }
  EXPECT_FALSE(sim.monitor().outcome()) << sim.monitor().reason();
  return sim.stateHash();
}

TEST(WheelContact, TheGroundWalkMakesTheContactsOfOneAlgorithmPerTriangle) {
  EXPECT_EQ(analyticRunHash(true, false), analyticRunHash(false, false));  // heightfield
  EXPECT_EQ(analyticRunHash(true, true), analyticRunHash(false, true));    // BVH mesh
}

// the wheel's tight box holds the cylinder, inside Bullet's box of the cylinder's local box, and
// leaves the bounding sphere (so the contact-breaking distance) as Bullet makes it
TEST(WheelContact, TheTightWheelBoxHoldsTheCylinderAndNoMore) {
  const btVector3 half{btScalar(kR), btScalar(kH), btScalar(kR)};
  const std::unique_ptr<btCylinderShape> tight = makeTightWheelCylinder(half);
  btCylinderShape bullet(half);
  tight->setMargin(btScalar(0.005));
  bullet.setMargin(btScalar(0.005));
  btVector3 c0, c1;
  btScalar r0 = 0, r1 = 0;
  tight->getBoundingSphere(c0, r0);
  bullet.getBoundingSphere(c1, r1);
  EXPECT_EQ(r0, r1);
  const btScalar pad = tight->getContactBreakingThreshold(gContactBreakingThreshold);
  for (double spin : {0.0, 0.3, kPi / 4, 1.2})
    for (double roll : {0.0, 0.2, -0.5})
      for (double yaw : {0.0, 0.7, 2.0}) {
        btTransform t;
        t.setOrigin(btVector3(1, 2, 3));
        btQuaternion q;
        q.setEulerZYX(btScalar(yaw), btScalar(spin), btScalar(roll));
        t.setRotation(q);
        btVector3 lo, hi, blo, bhi;
        tight->getAabb(t, lo, hi);
        bullet.getAabb(t, blo, bhi);
        for (int i = 0; i < 3; ++i) {
          EXPECT_LE(hi[i] - pad, bhi[i] + 1e-6);  // no larger than Bullet's box
          EXPECT_GE(lo[i] + pad, blo[i] - 1e-6);
        }
        // points on both tread rims lie inside
        for (int k = 0; k < 32; ++k) {
          const double a = 2 * kPi * k / 32;
          for (double side : {-1.0, 1.0}) {
            const btVector3 p = t * btVector3(btScalar(kR * std::cos(a)), btScalar(side * kH),
                                              btScalar(kR * std::sin(a)));
            for (int i = 0; i < 3; ++i) {
              EXPECT_LE(p[i], hi[i] - pad + 1e-6);
              EXPECT_GE(p[i], lo[i] + pad - 1e-6);
            }
          }
        }
      }
  // spun 45 degrees about its axle, Bullet's box reaches sqrt(2) radii; the tight one stays at one
  btTransform spun;
  spun.setIdentity();
  spun.setRotation(btQuaternion(btVector3(0, 1, 0), btScalar(kPi / 4)));
  btVector3 lo, hi, blo, bhi;
  tight->getAabb(spun, lo, hi);
  bullet.getAabb(spun, blo, bhi);
  EXPECT_NEAR(hi.x() - pad, kR, 1e-5);
  EXPECT_NEAR(bhi.x(), kR * std::sqrt(2.0), 1e-3);
}

}  // namespace
}  // namespace hapsim::engine
