// Behaviour tests of the Bullet vehicle on flat and tilted planes.

#include <gtest/gtest.h>

#include <cmath>

#include "core/units.h"
#include "engine/monitor.h"
#include "engine/vehicle.h"

namespace hapsim::engine {
namespace {

// a world with a large flat static box whose top face is z = 0
struct FlatWorld {
  World world;
  FlatWorld(double ground_friction = 1.0) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(0, 0, -0.5);
    world.addStaticBox({50, 50, 0.5}, pose, ground_friction);
  }
  void run(Vehicle& v, Monitor& m, double seconds) {
    const long n = std::lround(seconds / world.dt());
    for (long i = 0; i < n; ++i) {
      v.preStep();
      world.step();
      m.update(world, v);
    }
  }
};

TEST(Vehicle, SettlesOnItsWheelsWithTheStatedCentreOfMass) {
  FlatWorld f;
  Vehicle v(f.world, defaultScout2(), Eigen::Isometry3d::Identity());
  Monitor m;
  f.run(v, m, 1.0);
  EXPECT_NEAR(v.centerOfMass().z(), defaultScout2().com_height, 0.003);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(m.last().wheel_contact[i]) << "wheel " << i;
  double load = 0;
  for (double l : m.last().wheel_load) load += l;
  EXPECT_NEAR(load, 68.0 * 9.81, 0.02 * 68.0 * 9.81);
  // a rigid body on four points is statically indeterminate: the solver's split of the load among
  // the wheels is arbitrary within a few percent (cylinder contacts churn), so LTR is near 0 only
  EXPECT_NEAR(m.last().ltr, 0.0, 0.05);
  EXPECT_FALSE(m.outcome());
}

TEST(Vehicle, DrivesStraightWithLessThanOnePercentDrift) {
  FlatWorld f;
  Vehicle v(f.world, defaultScout2(), Eigen::Isometry3d::Identity());
  Monitor m;
  f.run(v, m, 0.5);
  v.setCommand({1.0, 0.0});
  f.run(v, m, 10.0);
  const Eigen::Vector3d p = v.basePose().translation();
  EXPECT_GT(p.x(), 8.5);  // 1 m/s for 10 s minus the 1 s ramp at 1 m/s^2
  EXPECT_LT(std::abs(p.y()), 0.01 * p.x());
  EXPECT_NEAR(v.forwardSpeed(), 1.0, 0.05);
}

TEST(Vehicle, TurnsLeftForPositiveYawRate) {
  FlatWorld f;
  Vehicle v(f.world, defaultScout2(), Eigen::Isometry3d::Identity());
  Monitor m;
  v.setCommand({0.0, 0.8});
  f.run(v, m, 3.0);
  EXPECT_GT(m.last().yaw, 0.3);
}

TEST(Vehicle, ParkedOnA20DegreeSideSlopeCreepsLessThanOneMillimetrePerSecond) {
  FlatWorld f;
  const double a = 20 * kDegToRad;
  // tilting gravity about x is a side slope falling towards -y
  f.world.setGravity({0, -9.81 * std::sin(a), -9.81 * std::cos(a)});
  Vehicle v(f.world, defaultScout2(), Eigen::Isometry3d::Identity());
  Monitor m;
  f.run(v, m, 2.0);  // settle
  const Eigen::Vector3d p0 = v.basePose().translation();
  f.run(v, m, 10.0);
  const Eigen::Vector3d p1 = v.basePose().translation();
  EXPECT_LT((p1 - p0).head<2>().norm() / 10.0, 1e-3);
  EXPECT_FALSE(m.outcome());
}

TEST(Vehicle, TipsOverOnASteepSideSlopeAndTheMonitorSaysSo) {
  FlatWorld f(1.5);
  const double a = 65 * kDegToRad;  // past the ~54 deg tip angle, below the slide angle atan(1.5)
  f.world.setGravity({0, -9.81 * std::sin(a), -9.81 * std::cos(a)});
  Vehicle v(f.world, defaultScout2(), Eigen::Isometry3d::Identity());
  Monitor m;
  f.run(v, m, 4.0);
  EXPECT_EQ(m.outcome(), Outcome::tipped) << m.reason();
}

TEST(Vehicle, RejectsAnInvalidDefinitionNamingTheField) {
  VehicleDef d = defaultScout2();
  d.wheel_radius = -1;
  try {
    validate(d, "vehicle");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.wheel_radius"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hapsim::engine
