// The vehicle on generated terrain: placement, drops, determinism.

#include "engine/vehicle_sim.h"
#include "core/units.h"

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "engine/terrain_gen.h"
#include "engine/terrain_shape.h"

namespace hapsim::engine {
namespace {

const Terrain& hills() {
  static const Terrain t = generateTerrain({});
  return t;
}

// drops the vehicle from `height` m above the ground and returns how far its base ends up below
// the ground under it (negative = above)
double dropDepth(bool mesh, double height) {
  TerrainCollisionOptions col;
  col.force_mesh = mesh;
  World world;
  world.setTerrain(hills(), col);
  Eigen::Isometry3d base = placeOnGround(hills(), defaultScout2(), {2.0, 3.0, 0.3});
  Vehicle v(world, defaultScout2(), base, height);
  for (int i = 0; i < 240 * 4; ++i) {
    v.preStep();
    world.step();
  }
  const Eigen::Vector3d p = v.basePose().translation();
  return groundHeight(hills(), p.x(), p.y()) - p.z();
}

TEST(VehicleSim, ADropOntoTheHeightfieldDoesNotTunnel) {
  EXPECT_LT(dropDepth(false, 10.0), 0.05);
  EXPECT_LT(dropDepth(false, 30.0), 0.05);
}

TEST(VehicleSim, ADropOntoTheMeshDoesNotTunnel) {
  EXPECT_LT(dropDepth(true, 10.0), 0.05);
  EXPECT_LT(dropDepth(true, 30.0), 0.05);
}

TEST(VehicleSim, StartsOnTheGroundAndRejectsAStartOffTheTerrain) {
  VehicleSim sim(hills(), defaultScout2(), {0, 0, 0});
  sim.run(1.0);
  EXPECT_FALSE(sim.monitor().outcome()) << sim.monitor().reason();
  int contacts = 0;
  for (bool c : sim.monitor().last().wheel_contact) contacts += c;
  EXPECT_GE(contacts, 3);
  EXPECT_THROW(VehicleSim(hills(), defaultScout2(), {500, 0, 0}), hapsim::InputError);
}

TEST(VehicleSim, SameInputsGiveTheSameFinalStateHash) {
  auto drive = [] {
    VehicleSim sim(hills(), defaultScout2(), {-5, -5, 0.7});
    for (int i = 0; i < 240 * 5; ++i) {
      sim.vehicle().setCommand({1.0, 0.3 * std::sin(0.01 * i)});
      sim.step();
    }
    return sim.stateHash();
  };
  const uint64_t a = drive(), b = drive();
  EXPECT_EQ(a, b);
  VehicleSim other(hills(), defaultScout2(), {-5, -5, 0.7001});
  other.run(0.1);
  EXPECT_NE(other.stateHash(), a);
}

TEST(VehicleSim, ARestingPoseOnASideSlopeSettlesInPlace) {
  TerrainGenOptions o;
  o.kind = "tilt_table";
  o.angle_deg = 25;
  const Terrain plate = generateTerrain(o);
  const Eigen::Isometry3d base = restingPose(plate, defaultScout2(), {0.0, 0.0, 0.0});
  // tilted with the plate (a side slope for a vehicle facing +x), heading kept
  const double tilt = radToDeg(std::acos(base.linear().col(2).z()));
  EXPECT_NEAR(tilt, 25.0, 0.01);
  EXPECT_NEAR(base.linear().col(0).z(), 0.0, 1e-9);
  EXPECT_NEAR(base.translation().z(), groundHeight(plate, 0.0, 0.0), 1e-6);
  VehicleSim sim(plate, defaultScout2(), base);
  sim.vehicle().brake();
  sim.run(1.0);
  EXPECT_FALSE(sim.monitor().outcome());
  // braked on μ = 1 at 25°: it lands from the spawn drop and stays (no fall onto the slope)
  EXPECT_LT((sim.monitor().last().position - base.translation()).norm(), 0.03);
  EXPECT_NEAR(radToDeg(std::fabs(sim.monitor().last().roll)), 25.0, 1.5);
  EXPECT_THROW(restingPose(plate, defaultScout2(), {100.0, 0.0, 0.0}), InputError);
}

TEST(VehicleSim, DrivingOffTheEdgeIsFellOff) {
  VehicleSim sim(hills(), defaultScout2(), {14.0, 0.0, 0.0});
  for (int i = 0; i < 240 * 20 && !sim.monitor().outcome(); ++i) {
    sim.vehicle().setCommand({1.0, 0.0});
    sim.step();
  }
  EXPECT_EQ(sim.monitor().outcome(), Outcome::fell_off) << sim.monitor().reason();
}

TEST(VehicleSim, CommandingIntoAWallIsStuck) {
  TerrainGenOptions gen;
  gen.kind = "flat";
  gen.size = 20.0;
  Terrain flat = generateTerrain(gen);
  Obstacle wall;
  wall.name = "obstacle_wall";
  // a 0.6 m high, 6 m wide wall 2 m ahead (two triangles per face are enough for a box)
  const float x0 = 2.0f, x1 = 2.3f, y0 = -3.0f, y1 = 3.0f, z1 = 0.6f;
  wall.mesh.vertices = {{x0, y0, 0},  {x1, y0, 0},  {x1, y1, 0},  {x0, y1, 0},
                        {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}};
  wall.mesh.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                         {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  flat.obstacles.push_back(wall);
  VehicleSim sim(flat, defaultScout2(), {0, 0, 0});
  for (int i = 0; i < 240 * 30 && !sim.monitor().outcome(); ++i) {
    sim.vehicle().setCommand({0.5, 0.0});
    sim.step();
  }
  EXPECT_EQ(sim.monitor().outcome(), Outcome::stuck) << sim.monitor().reason();
}

TEST(VehicleSim, DrivingAwayAndBackIsNotStuck) {
  // out 1 m and back to the start within one stuck window: the net displacement over the window
  // is ~0, but the vehicle did move (as after a turn on the spot and a drive back)
  TerrainGenOptions gen;
  gen.kind = "flat";
  gen.size = 20.0;
  const Terrain flat = generateTerrain(gen);
  MonitorDef mon;
  ASSERT_LE(mon.stuck_window_s, 10.0);
  VehicleSim sim(flat, defaultScout2(), {0, 0, 0}, WorldDef{}, TerrainCollisionOptions{}, mon);
  const Eigen::Vector2d start = sim.vehicle().basePose().translation().head<2>();
  double farthest = 0;
  for (int i = 0; i < 240 * 12 && !sim.monitor().outcome(); ++i) {
    const Eigen::Vector2d xy = sim.vehicle().basePose().translation().head<2>();
    const double out = (xy - start).x();
    farthest = std::max(farthest, out);
    // forward until 1 m out, then back toward the start and hold there (still commanding)
    const bool returning = farthest >= 1.0;
    sim.vehicle().setCommand({returning ? (out > 0.02 ? -0.3 : 0.0) : 0.3, 0.0});
    sim.step();
  }
  EXPECT_GE(farthest, 1.0);
  EXPECT_LT((sim.vehicle().basePose().translation().head<2>() - start).norm(), 0.15);
  EXPECT_FALSE(sim.monitor().outcome()) << sim.monitor().reason();
}

}  // namespace
}  // namespace hapsim::engine
