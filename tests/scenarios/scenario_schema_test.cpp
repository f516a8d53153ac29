// The scenario schema in-process: defaults, presets, overrides, terrain building.

#include "scenarios/scenario.h"

#include <gtest/gtest.h>
#include <filesystem>
#include <fstream>

#include "engine/input_error.h"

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
  EXPECT_NEAR(sc.spec.planner.params.slope_max, std::tan(15 * M_PI / 180), 1e-12);
  EXPECT_EQ(sc.spec.planner.params.mode, planner::Mode::full_tree);
  EXPECT_EQ(sc.spec.lidar.beams, 32);
  EXPECT_EQ(sc.spec.planner.budget.iterations, 77);
  EXPECT_THROW(parseOverride("novalue"), InputError);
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
  EXPECT_NEAR(sc.terrain.obstacles[0].pose.translation().z(), 5 * std::tan(10 * M_PI / 180) - 0.05,
              0.05);
}

}  // namespace
}  // namespace hapsim::scenarios
