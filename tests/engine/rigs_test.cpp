// The vehicle against rigid-body statics: tilt-table tip angle, pitch-over and climbable grade.

#include "engine/rigs.h"
#include "core/units.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hapsim::engine {
namespace {

TEST(Rigs, LateralTipAngleOfTheRigidAxleVehicleIsWithinOneDegreeOfAnalytic) {
  const VehicleDef d = defaultScout2();
  ASSERT_EQ(d.axle, Axle::kRigid);
  const TiltResult r = tiltLateral(d);
  ASSERT_TRUE(r.tipped);
  EXPECT_NEAR(r.tip_deg, computeStatics(d).tip_deg, 1.0);
  EXPECT_LE(r.lift_deg, r.tip_deg);
}

TEST(Rigs, SphereWheelsTipAboutTheContactPointUnderTheWheelCentre) {
  VehicleDef d = defaultScout2();
  d.wheel_shape = WheelShape::kSphere;
  const TiltResult r = tiltLateral(d);
  ASSERT_TRUE(r.tipped);
  EXPECT_NEAR(r.lift_deg, computeStatics(d).tip_deg, 1.0);  // atan((T/2) / H)
}

TEST(Rigs, AHigherCentreOfMassTipsEarlier) {
  VehicleDef high = defaultScout2();
  high.com_height = 0.30;
  const TiltResult low_r = tiltLateral(defaultScout2()), high_r = tiltLateral(high);
  EXPECT_LT(high_r.tip_deg, low_r.tip_deg - 3.0);
  EXPECT_NEAR(high_r.tip_deg, computeStatics(high).tip_deg, 1.0);
}

TEST(Rigs, PitchOverIsWithinOneDegreeOfAnalytic) {
  const VehicleDef d = defaultScout2();
  const TiltResult r = tiltPitch(d);
  ASSERT_TRUE(r.tipped);
  EXPECT_NEAR(r.tip_deg, computeStatics(d).pitch_over_deg, 1.0);
}

TEST(Rigs, ClimbsWithinOneDegreeOfAtanMuWhereTorqueSuffices) {
  const VehicleDef d = defaultScout2();
  ASSERT_GE(computeStatics(d).torque_climb_deg, 60.0);
  for (double mu : {0.3, 0.5, 0.7}) {
    const double measured = maxClimbDeg(d, mu);
    EXPECT_NEAR(measured, std::atan(mu) * kRadToDeg, 1.0) << "mu " << mu;
  }
}

TEST(Rigs, ALowTorqueLimitCapsTheGrade) {
  VehicleDef d = defaultScout2();
  d.motor_torque_max = 5.0;  // asin(4 * 5 / (0.165 * 68 * 9.81)) = 10.5 deg
  const double measured = maxClimbDeg(d, 0.7);
  EXPECT_LT(measured, computeStatics(d).torque_climb_deg + 0.5);
  EXPECT_GT(measured, computeStatics(d).torque_climb_deg - 2.0);
}

}  // namespace
}  // namespace hapsim::engine

namespace hapsim::engine {
namespace {

// the rigs on a flat heightfield of 0.1 m triangles, where the wheels meet the ground as they meet
// terrain: the analytic wheel contact must match the rigid-body statics there too
TEST(Rigs, OnATrianglePlateTheAnalyticWheelContactTipsPitchesAndClimbsWithinOneDegree) {
  const VehicleDef d = defaultScout2();
  TiltTableDef table;
  table.ground.triangles = true;
  table.ground.wheel_contact = WheelContact::kAnalytic;
  const TiltResult lat = tiltLateral(d, table), pitch = tiltPitch(d, table);
  ASSERT_TRUE(lat.tipped && pitch.tipped);
  EXPECT_NEAR(lat.tip_deg, computeStatics(d).tip_deg, 1.0);
  EXPECT_NEAR(pitch.tip_deg, computeStatics(d).pitch_over_deg, 1.0);
  InclineDef incline;
  incline.ground = table.ground;
  EXPECT_NEAR(maxClimbDeg(d, 0.5, incline), radToDeg(std::atan(0.5)), 1.0);
}

}  // namespace
}  // namespace hapsim::engine
