// DriveSession: the follower's limits are the only ones on the vehicle's command.
#include "scenarios/drive_session.h"

#include <gtest/gtest.h>

#include "engine/terrain_gen.h"

namespace hapsim::scenarios {
namespace {

// Forward speed after `seconds` of following a straight 10 m path on flat ground from rest.
double speedAfter(const planner::FollowerParams& follower, double seconds) {
  engine::TerrainGenOptions opt;
  opt.kind = "flat";
  opt.size = 20.0;
  const engine::Terrain terrain = engine::generateTerrain(opt);
  DriveSession session(terrain, engine::defaultScout2(), engine::StartPose{-5.0, 0.0, 0.0},
                       follower);
  session.settle(kSettleS);
  const std::vector<Eigen::Vector3d> path{{-5.0, 0.0, 0.0}, {5.0, 0.0, 0.0}};
  const long steps = std::lround(seconds / session.dt());
  for (long i = 0; i < steps; ++i) {
    if (session.followerDue()) session.follow(path, nullptr);
    session.step();
  }
  return session.sim().vehicle().forwardSpeed();
}

// The vehicle applies the command it is given (its motors limited by their torque only), so the
// follower's max_accel is the acceleration the robot drives with, above 1 m/s² too (the vehicle
// used to ramp every command at 1 m/s² of its own, hiding a faster follower limit).
TEST(DriveSession, TheRobotAcceleratesAtTheFollowersLimit) {
  planner::FollowerParams slow, fast;
  slow.max_accel = 0.5;
  fast.max_accel = 2.0;
  // ramped at 0.5 m/s² for 0.8 s: 0.4 m/s; at 2 m/s²: 1.0 m/s (cruise) after 0.5 s
  EXPECT_NEAR(speedAfter(slow, 0.8), 0.4, 0.05);
  EXPECT_NEAR(speedAfter(fast, 0.8), fast.max_speed, 0.05);
}

}  // namespace
}  // namespace hapsim::scenarios
