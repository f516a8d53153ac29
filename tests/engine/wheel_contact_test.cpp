// The analytic wheel-triangle contact: closed-form cases, and the vehicle driving on it beside
// Bullet's GJK contact.

#include "engine/wheel_contact.h"
#include "core/units.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/terrain_gen.h"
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

}  // namespace
}  // namespace hapsim::engine
