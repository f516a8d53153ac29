// Closed-loop runs of small scenarios through the real binary: folder contract, callbacks,
// overrides, determinism across processes.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/apps/cli_runner.h"

namespace fs = std::filesystem;
using hapsim::test::runHapsim;

namespace {

// a flat plate with a wall of boxes between start and goal: short, but the planner must go around
const char* kScenario = R"(
return {
  name = "wall",
  seed = 3,
  terrain = { generate = { kind = "flat", size = 16 },
              obstacles = { { kind = "box", x = 0, y = 0.5, size_x = 0.4, size_y = 3.0, height = 0.6 } } },
  start = { x = -3, y = 0, yaw = 0 },
  goal = { x = 3, y = 0 },
  planner = { footprint_half_width = 0.5 },
  limits = { sim_time_s = 60 },
  tick_every_s = 1.0,
  on_start = function(sim) sim.log("start_x", sim.pose().x) end,
  on_tick = function(sim, t) sim.log("last_tick", t); sim.log("random", math.random()) end,
  on_event = function(sim, ev) if ev.type == "outcome" then sim.log("outcome_seen", ev.outcome) end end,
}
)";

std::string writeScenario(const std::string& name, const std::string& text) {
  const fs::path p = fs::path(testing::TempDir()) / name;
  std::ofstream(p) << text;
  return p.string();
}

nlohmann::json result(const fs::path& dir) {
  std::ifstream f(dir / "result.json");
  return nlohmann::json::parse(f);
}

TEST(Run, CopiesTheModulesTheScenarioRequiredBesideIt) {
  const fs::path dir = fs::path(testing::TempDir()) / "run_modules";
  fs::remove_all(dir);
  fs::create_directories(dir / "lib");
  const std::string module = "return { x = 1.5, y = 0 }\n";
  std::ofstream(dir / "lib" / "near_goal.lua") << module;
  std::ofstream(dir / "near.lua") << R"(
return {
  terrain = { generate = { kind = "flat", size = 8 } },
  start = { x = 0, y = 0, yaw = 0 },
  goal = require("near_goal"),
  limits = { sim_time_s = 20 },
}
)";
  const fs::path out = dir / "out";
  const auto r = runHapsim("run '" + (dir / "near.lua").string() + "' --out '" + out.string() +
                           "' --no-render --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(result(out)["outcome"], "reached");
  std::ifstream copy(out / "lib" / "near_goal.lua");
  std::stringstream text;
  text << copy.rdbuf();
  EXPECT_EQ(text.str(), module);
}

TEST(Run, WritesTheRunFolderContractAndReachesAroundAWall) {
  const std::string file = writeScenario("wall.lua", kScenario);
  const fs::path out = fs::path(testing::TempDir()) / "run_wall";
  const auto r = runHapsim("run '" + file + "' --out '" + out.string() + "' --no-render --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f :
       {"result.json", "trajectory.csv", "planner.csv", "events.jsonl", "scenario.lua"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto j = result(out);
  EXPECT_EQ(j["outcome"], "reached");
  EXPECT_EQ(j["scenario"], "wall");
  EXPECT_EQ(j["seed"], 3);
  for (const char* k :
       {"sim_time_s", "wall_time_s", "rtf", "path_length_m", "max_roll_deg", "max_pitch_deg",
        "max_abs_ltr", "subgoals", "tree_nodes_peak", "tree_nodes_created", "graph_vertices",
        "graph_edges", "hazards", "planner_bytes_peak", "planner_tick_ms_p50",
        "planner_tick_ms_p99", "trajectory_hash", "params"})
    EXPECT_TRUE(j.contains(k)) << k;
  // what a reproduction needs (docs/determinism.md)
  for (const char* k : {"hapsim", "commit", "bullet", "embree", "embree_isa", "assimp", "gdal",
                        "lua", "glibc", "libm", "cpu"})
    EXPECT_FALSE(j["provenance"][k].get<std::string>().empty()) << k;
  EXPECT_EQ(j["provenance"]["embree_isa"], "sse2");
  // the path had to leave the straight line to pass the wall
  EXPECT_GT(j["path_length_m"].get<double>(), 6.2);
  // callbacks ran and logged
  EXPECT_NEAR(j["log"]["start_x"].get<double>(), -3.0, 0.02);  // after the 0.5 s settle
  EXPECT_GT(j["log"]["last_tick"].get<double>(), 1.0);
  EXPECT_EQ(j["log"]["outcome_seen"], "reached");
  std::ifstream csv(out / "trajectory.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,x,y,z,roll,pitch,yaw,v,omega,ltr");
  std::ifstream pcsv(out / "planner.csv");
  std::getline(pcsv, header);
  EXPECT_EQ(
      header,
      "t,tree_nodes,tree_nodes_created,graph_vertices,graph_edges,hazards,planner_bytes,tick_ms");
}

TEST(Run, SameSeedSameTrajectoryHashInTwoProcessesAndAnotherSeedDiffers) {
  const std::string file = writeScenario("wall_det.lua", kScenario);
  auto hashOf = [&](const std::string& extra, const std::string& dir) {
    const fs::path out = fs::path(testing::TempDir()) / dir;
    const auto r =
        runHapsim("run '" + file + "' --out '" + out.string() + "' --no-render --quiet " + extra);
    EXPECT_LE(r.exit_code, 1) << r.err;
    const auto j = result(out);
    return std::make_pair(j["trajectory_hash"].get<std::string>(),
                          j["log"]["random"].get<double>());
  };
  const auto a = hashOf("", "det_a"), b = hashOf("", "det_b"), c = hashOf("--seed 4", "det_c");
  EXPECT_EQ(a, b);
  EXPECT_NE(a.first, c.first);
  EXPECT_NE(a.second, c.second);  // math.random follows the run's seed too
}

TEST(Run, SetOverridesAKeyAndTheScriptCanStopTheRun) {
  const std::string file = writeScenario("wall_set.lua", kScenario);
  const fs::path out = fs::path(testing::TempDir()) / "run_set";
  const auto r = runHapsim("run '" + file + "' --out '" + out.string() +
                           "' --no-render --quiet --set limits.sim_time_s=2 --set name=short");
  EXPECT_EQ(r.exit_code, 1);
  const auto j = result(out);
  EXPECT_EQ(j["outcome"], "timeout");
  EXPECT_EQ(j["scenario"], "short");
  EXPECT_NEAR(j["sim_time_s"].get<double>(), 2.0, 0.01);

  const std::string stopper = writeScenario("stopper.lua", R"(
return {
  terrain = { generate = { kind = "flat", size = 10 } },
  start = { x = 0, y = 0 }, goal = { x = 4, y = 0 },
  on_tick = function(sim, t) if t > 1 then sim.stop("stuck") end end,
}
)");
  const fs::path out2 = fs::path(testing::TempDir()) / "run_stop";
  EXPECT_EQ(runHapsim("run '" + stopper + "' --out '" + out2.string() + "' --no-render --quiet")
                .exit_code,
            1);
  EXPECT_EQ(result(out2)["outcome"], "stuck");
}

TEST(Run, APushTipsTheVehicleAndTheOutcomeSaysSo) {
  const std::string file = writeScenario("push.lua", R"(
return {
  terrain = { generate = { kind = "flat", size = 16 } },
  start = { x = 0, y = 0 }, goal = { x = 4, y = 0 },
  tick_every_s = 0.5,
  on_tick = function(sim, t) if t > 1 and t < 1.6 then sim.push(0, 150, 0, 0.3) end end,
}
)");
  const fs::path out = fs::path(testing::TempDir()) / "run_push";
  EXPECT_EQ(
      runHapsim("run '" + file + "' --out '" + out.string() + "' --no-render --quiet").exit_code,
      1);
  EXPECT_EQ(result(out)["outcome"], "tipped");
}

}  // namespace

namespace {

TEST(BenchLoop, ReportsLoopAndPhysicsRealTimeFactorsAndTheirRatio) {
  const std::string file = writeScenario("bench_flat.lua", R"(
return {
  terrain = { generate = { kind = "flat", size = 12 } },
  start = { x = -2, y = 0 }, goal = { x = 2, y = 0 },
  limits = { sim_time_s = 20 },
}
)");
  const auto r = runHapsim("bench loop --json --scenario '" + file + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["rtf_loop"].get<double>(), 0.0);
  EXPECT_GT(j["rtf_physics"].get<double>(), 0.0);
  EXPECT_NEAR(j["ratio"].get<double>(),
              j["rtf_loop"].get<double>() / j["rtf_physics"].get<double>(), 1e-9);
  EXPECT_EQ(j["outcome"], "reached");
  // both wheel contacts, each with its per-phase CPU breakdown
  ASSERT_EQ(j["runs"].size(), 2u);
  for (const auto& run : j["runs"]) {
    const auto& p = run["phases_cpu"];
    EXPECT_GT(p["physics_s"].get<double>(), 0.0) << run["wheel_contact"];
    EXPECT_GT(p["lidar_s"].get<double>(), 0.0) << run["wheel_contact"];
    EXPECT_GT(p["planner_s"].get<double>(), 0.0) << run["wheel_contact"];
    EXPECT_LE(p["physics_contacts_s"].get<double>() + p["physics_solver_s"].get<double>(),
              p["physics_s"].get<double>())
        << run["wheel_contact"];
    EXPECT_GT(p["ticks"].get<long>(), 0) << run["wheel_contact"];
    EXPECT_EQ(run["outcome"], "reached") << run["wheel_contact"];
  }
  EXPECT_EQ(j["runs"][0]["wheel_contact"], "gjk");
  EXPECT_EQ(j["runs"][1]["wheel_contact"], "analytic");
}

TEST(BenchPlanner, FromRunReplaysTheRunsTicksAndSaysTheyMatch) {
  const std::string file = writeScenario("bench_planner_flat.lua", R"(
return {
  terrain = { generate = { kind = "flat", size = 12 } },
  start = { x = -2, y = 0 }, goal = { x = 2, y = 0 },
  limits = { sim_time_s = 20 },
}
)");
  const auto r = runHapsim("bench planner --json --repeats 2 --from-run '" + file + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mode"], "from_run");
  EXPECT_EQ(j["outcome"], "reached");
  const long ticks = j["ticks"].get<long>();
  EXPECT_GT(ticks, 5);
  EXPECT_EQ(j["samples"].get<long>(), 2 * ticks);
  EXPECT_EQ(j["tick_cpu_ms_p99_per_replay"].size(), 2u);
  EXPECT_EQ(j["replay_matches"], true);
  EXPECT_EQ(j["replays_agree"], true);
  EXPECT_EQ(j["mismatched_ticks"].get<long>(), 0);
  EXPECT_TRUE(j["first_mismatch_tick"].is_null());
  const double p50 = j["tick_cpu_ms_p50"].get<double>(), p99 = j["tick_cpu_ms_p99"].get<double>();
  EXPECT_GT(p50, 0.0);
  EXPECT_LE(p50, p99);
  EXPECT_LE(p99, j["tick_cpu_ms_max"].get<double>());
  EXPECT_GT(j["loop_cpu_ms_p99"].get<double>(), 0.0);
  EXPECT_GE(j["loop_cpu_ms_max"].get<double>(), j["loop_cpu_ms_p99"].get<double>());
  EXPECT_FALSE(j["slowest_ticks"].empty());
  // --length belongs to the synthetic drive
  EXPECT_EQ(runHapsim("bench planner --length 10 --from-run '" + file + "'").exit_code, 2);
}

}  // namespace

namespace {

// every shipped scenario script loads against the schema and starts a run (1 s of sim time)
TEST(ShippedScenarios, EachLoadsAndRuns) {
  for (const char* name : {"demo.lua", "hills.lua", "forest.lua"}) {
    const std::string file = hapsim::test::sourceDir() + "/scenarios/" + name;
    const fs::path out = fs::path(testing::TempDir()) / (std::string("shipped_") + name);
    const auto r = runHapsim("run '" + file + "' --out '" + out.string() +
                             "' --no-render --quiet --set limits.sim_time_s=1");
    EXPECT_EQ(r.exit_code, 1) << name << ": " << r.err;  // a 1 s run ends in timeout
    EXPECT_EQ(result(out)["outcome"], "timeout") << name;
  }
}

// A smoke version of scenarios/hazards.lua (the whole suite is a sweep users run): on the 2 m pit
// the robot starting 1.5 m from the rim reaches a goal beyond it without tipping, and a goal on
// the pit's floor ends `unreachable` (with its reason and evidence), never a fall into the pit.
// Both fell in before the blind-zone fill, the path-end and turn checks (docs/planner.md). The
// verdict comes after about 200 s (the no-progress budget is 150 s), hence the 300 s limit.
TEST(HazardSuite, SmokePitRimStartAndPitFloor) {
  const std::string file = hapsim::test::sourceDir() + "/scenarios/hazards/pits.lua";
  struct Case {
    const char* name;
    const char* set;
    const char* outcome;
  };
  for (const Case& c : {Case{"rim_start",
                             "--set start.x=-4 --set start.y=0 --set start.yaw=0.4636 "
                             "--set goal.x=8 --set goal.y=6",
                             "reached"},
                        Case{"pit_floor",
                             "--set start.x=-10 --set start.y=0 --set start.yaw=0 "
                             "--set goal.x=0 --set goal.y=0 --set limits.sim_time_s=300",
                             "unreachable"}}) {
    const fs::path out = fs::path(testing::TempDir()) / (std::string("hazard_") + c.name);
    const auto r =
        runHapsim("run '" + file + "' --out '" + out.string() + "' --no-render --quiet " + c.set);
    const nlohmann::json res = result(out);
    EXPECT_EQ(res["outcome"], c.outcome) << c.name << ": " << res["outcome_reason"] << r.err;
    EXPECT_LT(res["max_roll_deg"].get<double>(), 30.0) << c.name;
    EXPECT_LT(res["max_pitch_deg"].get<double>(), 30.0) << c.name;
    if (std::string(c.outcome) == "unreachable") {
      EXPECT_NE(res["unreachable_reason"], "none");
      EXPECT_GT(res["closest_approach_m"].get<double>(), 2.5);  // never onto the 5 m pit's floor
    }
  }
}

}  // namespace
