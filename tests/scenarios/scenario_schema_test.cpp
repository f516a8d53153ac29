// The scenario schema in-process: defaults, presets, overrides, terrain building (obstacles, the
// canopy, generator fields).

#include "core/units.h"
#include "scenarios/scenario.h"

#include <gtest/gtest.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "core/input_error.h"
#include "engine/ray_caster.h"
#include "engine/terrain_shape.h"
#include "engine/vehicle.h"

namespace hapsim::scenarios {
namespace {

const char* kMinimal = R"(
return {
  terrain = { generate = { kind = "flat", size = 10 } },
  start = { x = 1, y = 2, yaw = 0.5 },
  goals = { { x = 3, y = 0 }, { x = -3, y = 0 } },
}
)";

TEST(ScenarioSchema, DefaultsAndGoalsList) {
  Scenario sc = loadScenarioString(kMinimal, "minimal.lua", ".");
  EXPECT_EQ(sc.spec.name, "minimal");
  EXPECT_EQ(sc.spec.goals.size(), 2u);
  EXPECT_DOUBLE_EQ(sc.spec.start.yaw, 0.5);
  EXPECT_EQ(sc.spec.vehicle.name, "scout2");
  EXPECT_EQ(sc.spec.lidar.beams, 16);
  EXPECT_EQ(sc.spec.planner.params.mode, planner::Mode::hap);
  EXPECT_FALSE(sc.terrain.ground.triangles.empty());
}

TEST(ScenarioSchema, OverridesReachNestedKeysAndParseValues) {
  Scenario sc = loadScenarioString(
      kMinimal, "minimal.lua", ".",
      {parseOverride("planner.slope_max_deg=15"), parseOverride("planner.mode=full_tree"),
       parseOverride("lidar.preset=os32"), parseOverride("planner.budget.iterations=77")});
  EXPECT_NEAR(sc.spec.planner.params.slope_max, std::tan(degToRad(15)), 1e-12);
  EXPECT_EQ(sc.spec.planner.params.mode, planner::Mode::full_tree);
  EXPECT_EQ(sc.spec.lidar.beams, 32);
  EXPECT_EQ(sc.spec.planner.budget.iterations, 77);
  EXPECT_THROW(parseOverride("novalue"), InputError);
  // "inf" is a word, as in a script: the overhang band's way of saying off
  const Scenario off = loadScenarioString(kMinimal, "minimal.lua", ".",
                                          {parseOverride("map.overhang_clearance=inf")});
  EXPECT_TRUE(std::isinf(off.spec.map.overhang_clearance));
  EXPECT_THROW(loadScenarioString(kMinimal, "minimal.lua", ".",
                                  {parseOverride("planner.slope_max_deg=nan")}),
               InputError);
}

// `vehicle = "scout2"` and `lidar = "os32"` are presets: a --set below them makes them the
// preset's table first, as a script would write { preset = "os32", beams = ... }
TEST(ScenarioSchema, AnOverrideBelowAPresetNameKeepsThePreset) {
  const char* presets = R"(
return {
  terrain = { generate = { kind = "flat", size = 10 } },
  start = { x = 1, y = 2 }, goal = { x = 3, y = 0 },
  vehicle = "scout2", lidar = "os32",
}
)";
  Scenario sc = loadScenarioString(
      presets, "presets.lua", ".",
      {parseOverride("vehicle.wheel_contact=analytic"), parseOverride("lidar.range_max=50")});
  EXPECT_EQ(sc.spec.vehicle.name, "scout2");
  ASSERT_TRUE(sc.spec.vehicle.wheel_contact.has_value());
  EXPECT_EQ(*sc.spec.vehicle.wheel_contact, engine::WheelContact::kAnalytic);
  EXPECT_EQ(sc.spec.lidar.beams, 32);  // still the os32
  EXPECT_DOUBLE_EQ(sc.spec.lidar.range_max, 50.0);
  // any other string is not a table
  EXPECT_THROW(
      loadScenarioString(presets, "presets.lua", ".", {parseOverride("terrain.generate.kind.x=1")}),
      InputError);
}

TEST(ScenarioSchema, ABadValueFromAModuleNamesTheModulesLine) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "schema_modules";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "lib");
  const std::string lib = (dir / "lib" / "common.lua").string();
  std::ofstream(lib) << "return {\n  terrain = { generate = { kind = \"flat\", size = 10 } },\n"
                        "  start = { x = 0, y = 0 },\n  goal_tolerance = -1,\n}\n";
  try {
    loadScenarioString("local s = require('common')\ns.goal = { x = 3, y = 0 }\nreturn s\n",
                       "uses_common.lua", dir.string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(lib + ":4: scenario.goal_tolerance = -1", 0), 0u)
        << e.what();
  }
}

TEST(ScenarioSchema, SeedFlagWinsOverTheScript) {
  Scenario sc = loadScenarioString(kMinimal, "seeded.lua", ".", {}, 42);
  EXPECT_EQ(sc.spec.seed, 42u);
}

TEST(ScenarioSchema, ObstaclesArePlacedOnTheGround) {
  Scenario sc = loadScenarioString(R"(
return {
  terrain = { generate = { kind = "ramp", angle_deg = 10 },
              obstacles = { { kind = "cylinder", x = 5, y = 0, radius = 0.3, height = 2 } } },
  start = { x = -2, y = 0 }, goal = { x = 2, y = 1.5 },
}
)",
                                   "ramp.lua", ".");
  ASSERT_EQ(sc.terrain.obstacles.size(), 1u);
  // the ramp rises from x = 0 at 10 deg: the cylinder's base sits at about 5 tan 10 deg
  EXPECT_NEAR(sc.terrain.obstacles[0].pose.translation().z(), 5 * std::tan(degToRad(10)) - 0.05,
              0.05);
}

const char* kCanopy = R"(
return {
  terrain = { generate = { kind = "flat", size = 20 },
              obstacles = { { kind = "canopy", x = 0, y = 0 } } },
  start = { x = 2.5, y = 0 }, goal = { x = 8, y = 0 },
}
)";

// the world-frame bounding box of an obstacle
Eigen::AlignedBox3d worldBox(const engine::Obstacle& o) {
  Eigen::AlignedBox3d box;
  for (const auto& v : o.mesh.vertices) box.extend(o.pose * v.cast<double>());
  return box;
}

// the message of the InputError loading `code` throws ("" when none)
std::string loadError(const std::string& code, const std::string& name,
                      const std::string& dir = ".") {
  try {
    loadScenarioString(code, name, dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioSchema, CanopyIsATrunkAndAFoliageDiscWithUniqueNames) {
  const Scenario sc = loadScenarioString(kCanopy, "canopy.lua", ".");
  ASSERT_EQ(sc.terrain.obstacles.size(), 2u);
  const engine::Obstacle& trunk = sc.terrain.obstacles[0];
  const engine::Obstacle& canopy = sc.terrain.obstacles[1];
  EXPECT_EQ(trunk.name, "obstacle_1_trunk");
  EXPECT_EQ(canopy.name, "obstacle_1_canopy");
  // defaults: trunk 0.2 m from below the ground to 3 m; foliage 5 m in radius from 1.2 to 3 m
  const Eigen::AlignedBox3d t = worldBox(trunk), c = worldBox(canopy);
  EXPECT_LT(t.min().z(), 0.0);
  EXPECT_NEAR(t.max().z(), 3.0, 1e-6);
  EXPECT_NEAR(t.max().x(), 0.2, 1e-6);
  EXPECT_NEAR(c.min().z(), 1.2, 1e-6);
  EXPECT_NEAR(c.max().z(), 3.0, 1e-6);
  EXPECT_NEAR(c.max().x(), 5.0, 1e-6);
  EXPECT_NEAR(c.min().y(), -5.0, 1e-6);  // vertices on the circle
}

TEST(ScenarioSchema, ALidarRayFromUnderTheCanopyHitsItsBase) {
  const Scenario sc = loadScenarioString(kCanopy, "canopy.lua", ".");
  const engine::RayCaster caster(sc.terrain);
  const engine::RayHit up =
      caster.cast(Eigen::Vector3f(2.5f, 0.5f, 0.5f), Eigen::Vector3f::UnitZ(), 30.0f);
  EXPECT_EQ(up.target, engine::kFirstObstacleTarget + 1);  // the canopy, not the trunk
  EXPECT_NEAR(up.range, 0.7, 1e-4);
  // sideways under it, a ray at 0.5 m meets the trunk only
  const engine::RayHit side =
      caster.cast(Eigen::Vector3f(4.0f, 0.0f, 0.5f), -Eigen::Vector3f::UnitX(), 30.0f);
  EXPECT_EQ(side.target, engine::kFirstObstacleTarget);
  EXPECT_NEAR(side.range, 4.0 - 0.2, 0.01);
}

TEST(ScenarioSchema, AVehicleUnderTheCanopyStandsWithoutTouchingIt) {
  const Scenario sc = loadScenarioString(kCanopy, "canopy.lua", ".");
  engine::World world;
  world.setTerrain(sc.terrain);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(2.5, 0, 0);
  engine::Vehicle v(world, sc.spec.vehicle, pose);
  for (int i = 0; i < 240; ++i) {
    v.brake();
    v.preStep();
    world.step();
  }
  const std::vector<btRigidBody*> bodies = world.terrainCollision()->bodies();
  const std::set<const btCollisionObject*> obstacles(bodies.begin() + 1, bodies.end());
  btDispatcher& d = *world.bullet().getDispatcher();
  for (int m = 0; m < d.getNumManifolds(); ++m) {
    const btPersistentManifold* mf = d.getManifoldByIndexInternal(m);
    const bool ours = v.isPart(mf->getBody0()) || v.isPart(mf->getBody1());
    const bool obstacle = obstacles.count(mf->getBody0()) || obstacles.count(mf->getBody1());
    if (ours && obstacle) {
      EXPECT_EQ(mf->getNumContacts(), 0);
    }
  }
  // upright on its wheels, its roof well below the canopy's base
  EXPECT_NEAR(v.basePose().translation().z(), 0.0, 0.02);
  EXPECT_LT(v.basePose().translation().z() + sc.spec.vehicle.height, 1.2 - 0.5);
  EXPECT_GT(v.basePose().linear()(2, 2), 0.999);
}

TEST(ScenarioSchema, StartsAndGoalsUnderACanopyAreFreeButNotAtItsTrunk) {
  EXPECT_EQ(loadError(kCanopy, "canopy.lua"), "");
  std::string code = kCanopy;
  code.replace(code.find("x = 2.5"), 7, "x = 0.3");
  const std::string err = loadError(code, "trunk.lua");
  EXPECT_NE(err.find("start (0.3, 0) is inside obstacle 'obstacle_1_trunk'"), std::string::npos)
      << err;
}

TEST(ScenarioSchema, BadCanopyKeysNameTheirLine) {
  const std::string err = loadError(R"(
return {
  terrain = { generate = { kind = "flat", size = 20 },
              obstacles = { { kind = "canopy", x = 0, y = 0,
                              canopy_base = 2.5, canopy_top = 2 } } },
  start = { x = 8, y = 0 }, goal = { x = -8, y = 0 },
}
)",
                                    "canopy_top.lua");
  EXPECT_EQ(err.rfind("canopy_top.lua:5: scenario.terrain.obstacles[1].canopy_top = 2: expected "
                      "a height above canopy_base = 2.5 m",
                      0),
            0u)
      << err;
  const std::string radius = loadError(R"(
return {
  terrain = { generate = { kind = "flat", size = 20 },
              obstacles = { { kind = "canopy", x = 0, y = 0, trunk_radius = 6 } } },
  start = { x = 8, y = 0 }, goal = { x = -8, y = 0 },
}
)",
                                       "trunk.lua");
  EXPECT_EQ(radius.rfind("trunk.lua:4: scenario.terrain.obstacles[1].trunk_radius = 6: expected "
                         "a radius below canopy_radius = 5 m",
                         0),
            0u)
      << radius;
  const std::string base = loadError(R"(
return {
  terrain = { generate = { kind = "flat", size = 20 },
              obstacles = { { kind = "canopy", x = 0, y = 0, canopy_base = 0 } } },
  start = { x = 8, y = 0 }, goal = { x = -8, y = 0 },
}
)",
                                     "base.lua");
  EXPECT_EQ(base.rfind("base.lua:4: scenario.terrain.obstacles[1].canopy_base = 0: expected a "
                       "number in [0.01, 1000] m",
                       0),
            0u)
      << base;
}

TEST(ScenarioSchema, HazardGeneratorsAndTheirBadFieldsNameTheLine) {
  const Scenario sc = loadScenarioString(R"(
return {
  terrain = { generate = { kind = "knife_ridge", angle_deg = 60, pass_width = 3 } },
  start = { x = -8, y = 0 }, goal = { x = 8, y = 0 },
}
)",
                                         "ridge.lua", ".");
  ASSERT_TRUE(sc.spec.terrain.generate.has_value());
  EXPECT_EQ(*sc.spec.terrain.generate->angle_deg, 60.0);
  EXPECT_NEAR(engine::groundHeight(sc.terrain, 0, 10), 3.0, 1e-5);
  EXPECT_NEAR(engine::groundHeight(sc.terrain, 0, 0), 0.0, 1e-9);

  const std::string depth = loadError(R"(
return {
  terrain = { generate = { kind = "pits",
                           depth = 40 } },
  start = { x = 8, y = 0 }, goal = { x = -8, y = 0 },
}
)",
                                      "deep.lua");
  EXPECT_EQ(depth.rfind("deep.lua:4: scenario.terrain.generate.depth = 40: expected a number in "
                        "(0, 30) m (below size)",
                        0),
            0u)
      << depth;
  // a default that clashes with a field given is named, as the default
  const std::string pit = loadError(R"(
return {
  terrain = { generate = { kind = "pits", size = 8, count = 2 } },
  start = { x = 0, y = 0 }, goal = { x = 1, y = 0 },
}
)",
                                    "pit.lua");
  EXPECT_NE(pit.find("pit.lua:3: scenario.terrain.generate.pit_size = 5 (the default): expected"),
            std::string::npos)
      << pit;
  const std::string type = loadError(R"(
return {
  terrain = { generate = { kind = "terrace", steps = 1.5 } },
  start = { x = 0, y = 0 }, goal = { x = 1, y = 0 },
}
)",
                                     "steps.lua");
  EXPECT_EQ(
      type.rfind("steps.lua:3: scenario.terrain.generate.steps = 1.5: expected an integer", 0), 0u)
      << type;
}

// a folder of mesh files for the tests below: a tilted 2 x 1 m plate (z 0.5..1), and a 20 x 20 m
// world of OBJ objects with a solar-panel row, two pipes and a rocky patch on a flat ground
std::string meshDir() {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "schema_meshes";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "plate.obj") << "v 0 0 0.5\nv 2 0 0.5\nv 2 1 1\nv 0 1 1\nf 1 2 3\nf 1 3 4\n";
  std::ofstream(dir / "solar.obj")
      << "o ground\nv -10 -10 0\nv 10 -10 0\nv 10 10 0\nv -10 10 0\nf 1 2 3\nf 1 3 4\n"
         "o panel_row_1\nv 2 -5 0.5\nv 4 -5 1\nv 4 5 1\nv 2 5 0.5\nf 5 6 7\nf 5 7 8\n"
         "o pipe_a\nv -4 -6 0.2\nv -4 6 0.2\nv -3.8 6 0.4\nf 9 10 11\n"
         "o pipe_bb\nv -6 -6 0.2\nv -6 6 0.2\nv -5.8 6 0.4\nf 12 13 14\n"
         "o rocky_patch\nv 6 6 0.01\nv 8 6 0.01\nv 8 8 0.01\nf 15 16 17\n";
  return dir.string();
}

std::vector<std::string> obstacleNames(const engine::Terrain& t) {
  std::vector<std::string> names;
  for (const auto& o : t.obstacles) names.push_back(o.name);
  return names;
}

TEST(ScenarioSchema, TerrainNamePatternsMakeStructuresObstacles) {
  const std::string dir = meshDir();
  const Scenario plain = loadScenarioString(R"(
return { terrain = "solar.obj", start = { x = -8, y = 0 }, goal = { x = 8, y = 0 } }
)",
                                            "plain.lua", dir);
  EXPECT_EQ(obstacleNames(plain.terrain), std::vector<std::string>{"rocky_patch"});
  const Scenario sc = loadScenarioString(R"(
return {
  terrain = { file = "solar.obj", obstacle_names = { "panel*", "PIPE_?" },
              ground_names = { "rocky*" } },
  start = { x = -8, y = 0 }, goal = { x = 8, y = 0 },
}
)",
                                         "solar.lua", dir);
  EXPECT_EQ(sc.spec.terrain.load.obstacle_names, (std::vector<std::string>{"panel*", "PIPE_?"}));
  EXPECT_EQ(obstacleNames(sc.terrain), (std::vector<std::string>{"panel_row_1", "pipe_a"}));
  EXPECT_EQ(sc.terrain.ground.triangles.size(), 4u);  // ground, pipe_bb, rocky_patch
}

TEST(ScenarioSchema, AHugeUnknownKeyIsNamedShortOnItsLine) {
  const std::string key(100000, 'k');
  const std::string err =
      loadError("return {\n  terrain = { generate = { kind = \"flat\" } },\n  " + key +
                    " = 1,\n  start = { x = 0, y = 0 }, goal = { x = 1, y = 0 },\n}\n",
                "huge.lua");
  EXPECT_EQ(err.rfind("huge.lua:3: unknown key 'scenario.kkkk", 0), 0u) << err.substr(0, 200);
  EXPECT_NE(err.find("... (100000 characters)'"), std::string::npos) << err.substr(0, 200);
  EXPECT_LT(err.size(), 600u);
}

TEST(ScenarioSchema, BadNamePatternKeysNameTheirLine) {
  const std::string dir = meshDir();
  auto err = [&](const std::string& terrain_keys) {
    return loadError("return {\n  terrain = { file = \"solar.obj\",\n    " + terrain_keys +
                         " },\n  start = { x = -8, y = 0 }, goal = { x = 8, y = 0 },\n}\n",
                     "pat.lua", dir);
  };
  auto expectStart = [](const std::string& msg, const std::string& start) {
    EXPECT_EQ(msg.rfind(start, 0), 0u) << msg;
  };
  expectStart(err("obstacle_names = \"panel*\""),
              "pat.lua:3: scenario.terrain.obstacle_names = \"panel*\": expected a list of name "
              "patterns (strings; * matches any run, ? one character)");
  expectStart(
      err("ground_names = { first = \"panel*\" }"),
      "pat.lua:3: scenario.terrain.ground_names = <table>: expected a list of name patterns");
  expectStart(err("obstacle_names = { \"panel*\", 5 }"),
              "pat.lua:3: scenario.terrain.obstacle_names[2] = 5: expected a non-empty string");
  expectStart(err("obstacle_names = { \"\" }"),
              "pat.lua:3: scenario.terrain.obstacle_names[1] = \"\": expected a non-empty string");
  expectStart(err("obstacle_name = { \"panel*\" }"),
              "pat.lua:3: unknown key 'scenario.terrain.obstacle_name' (did you mean "
              "'obstacle_names'?)");
  // a pattern that matches nothing in the file names the script, the file and the pattern
  const std::string none = err("obstacle_names = { \"pannel*\" }");
  EXPECT_EQ(none.rfind("pat.lua: terrain: " + dir, 0), 0u) << none;
  EXPECT_NE(none.find("obstacle_names pattern 'pannel*' matches no node or mesh name"),
            std::string::npos)
      << none;
  // not for a generator
  expectStart(loadError(R"(
return {
  terrain = { generate = { kind = "flat", size = 20 },
              ground_names = { "ground" } },
  start = { x = 8, y = 0 }, goal = { x = -8, y = 0 },
}
)",
                        "gen.lua"),
              "gen.lua:4: scenario.terrain.ground_names = <table>: expected no ground_names: it "
              "names meshes in a mesh terrain file");
}

TEST(ScenarioSchema, WorldPlacedMeshKeepsItsFileCoordinates) {
  const std::string dir = meshDir();
  const Scenario sc = loadScenarioString(R"(
return {
  terrain = { generate = { kind = "flat", size = 20 },
              obstacles = { { kind = "mesh", file = "plate.obj", placement = "world" },
                            { kind = "mesh", file = "plate.obj", placement = "world",
                              yaw = math.pi / 2, offset = { x = 3, y = -2, z = 0.25 } },
                            { kind = "mesh", file = "plate.obj", x = -5, y = 5 } } },
  start = { x = -8, y = 0 }, goal = { x = 8, y = 0 },
}
)",
                                         "world.lua", dir);
  ASSERT_EQ(sc.terrain.obstacles.size(), 3u);
  EXPECT_EQ(sc.spec.terrain.obstacles[1].placement, Placement::kWorld);
  // as in the file
  const Eigen::AlignedBox3d a = worldBox(sc.terrain.obstacles[0]);
  EXPECT_LT((a.min() - Eigen::Vector3d(0, 0, 0.5)).norm(), 1e-6);
  EXPECT_LT((a.max() - Eigen::Vector3d(2, 1, 1)).norm(), 1e-6);
  // turned 90 deg about the world z axis ((x, y) -> (-y, x)), then moved by the offset
  const Eigen::AlignedBox3d b = worldBox(sc.terrain.obstacles[1]);
  EXPECT_LT((b.min() - Eigen::Vector3d(2, -2, 0.75)).norm(), 1e-6);
  EXPECT_LT((b.max() - Eigen::Vector3d(3, 0, 1.25)).norm(), 1e-6);
  // placement = "ground" (the default) as before: the file's origin set on the ground at (x, y)
  EXPECT_LT((sc.terrain.obstacles[2].pose.translation() - Eigen::Vector3d(-5, 5, -0.05)).norm(),
            1e-9);
}

TEST(ScenarioSchema, BadPlacementKeysNameTheirLineOrTheObstacle) {
  const std::string dir = meshDir();
  auto err = [&](const std::string& obstacle) {
    return loadError("return {\n  terrain = { generate = { kind = \"flat\", size = 20 },\n" +
                         std::string("    obstacles = { { ") + obstacle +
                         " } } },\n  start = { x = -8, y = 0 }, goal = { x = 8, y = 0 },\n}\n",
                     "place.lua", dir);
  };
  auto expectStart = [](const std::string& msg, const std::string& start) {
    EXPECT_EQ(msg.rfind(start, 0), 0u) << msg;
  };
  const std::string mesh = "kind = \"mesh\", file = \"plate.obj\", ";
  expectStart(err(mesh + "placement = \"floating\""),
              "place.lua:3: scenario.terrain.obstacles[1].placement = \"floating\": expected one "
              "of ground, world");
  expectStart(err(mesh + "placement = \"world\", x = 3, y = 0"),
              "place.lua:3: scenario.terrain.obstacles[1].x = 3: expected no x with placement = "
              "\"world\": the mesh keeps its file coordinates; move it with offset = {x, y, z}");
  expectStart(err(mesh + "x = 3, y = 0, offset = { x = 1, y = 0, z = 0 }"),
              "place.lua:3: scenario.terrain.obstacles[1].offset = <table>: expected no offset "
              "with placement = \"ground\"");
  expectStart(err("kind = \"box\", placement = \"world\""),
              "place.lua:3: scenario.terrain.obstacles[1].placement = \"world\": expected "
              "\"ground\" for kind = \"box\" (placement = \"world\" applies to kind = \"mesh\")");
  expectStart(err(mesh + "placement = \"world\", offset = { x = 1, y = 2 }"),
              "place.lua:3: scenario.terrain.obstacles[1].offset = <table>: expected {x = .., y = "
              ".., z = ..} (m), all three; z is missing");
  expectStart(err(mesh + "placement = \"world\", offset = { x = 0/0, y = 2, z = 0 }"),
              "place.lua:3: scenario.terrain.obstacles[1].offset.x = nan: expected a number in");
  expectStart(err(mesh + "placement = \"world\", offset = { 1, 2, 3 }"),
              "place.lua:3: scenario.terrain.obstacles[1].offset = <table>: expected {x = .., y = "
              ".., z = ..} (m), all three; x is missing");
  // wholly off the terrain, or wholly under it: the obstacle's index and its box
  expectStart(err(mesh + "placement = \"world\", offset = { x = 50, y = 0, z = 0 }"),
              "place.lua: terrain.obstacles[1]: placement = \"world\" puts the mesh at x 50..52, "
              "y 0..1, z 0.5..1 m, entirely off the terrain (x -10..10, y -10..10 m); expected a "
              "box that overlaps it");
  expectStart(err(mesh + "placement = \"world\", offset = { x = 0, y = 0, z = -3 }"),
              "place.lua: terrain.obstacles[1]: placement = \"world\" puts the mesh at x 0..2, y "
              "0..1, z -2.5..-2 m, entirely below the terrain's lowest ground point (z 0 m)");
}

}  // namespace
}  // namespace hapsim::scenarios
