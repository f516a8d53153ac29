// hapsim benchmark through the real binary: planners x tasks x seeds, the leaderboard, resume,
// shards, bad input. A tiny suite (flat 12 m ground, 4 m drives) keeps it to seconds.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/apps/cli_runner.h"
#include "tests/scenarios/tiny_inputs.h"

namespace fs = std::filesystem;
using hapsim::test::runHapsim;

namespace {

fs::path suiteDir() {
  const fs::path d = fs::path(testing::TempDir()) / "benchmark_case";
  fs::create_directories(d);
  hapsim::test::writeFlatScenario(d / "flat.lua");
  std::ofstream(d / "suite.lua") << R"(
return {
  name = "tiny",
  planners = { "hap", "oracle", "greedy_local", "example_straight" },
  seeds = { 1 },
  set = { ["limits.sim_time_s"] = 25 },
  tasks = {
    { name = "east", scenario = "flat.lua" },
    { name = "north_east", scenario = "flat.lua", set = { ["goal.y"] = 2 } },
  },
}
)";
  return d;
}

nlohmann::json readJson(const fs::path& f) {
  std::ifstream in(f);
  return nlohmann::json::parse(in);
}

std::string readText(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Benchmark, WritesALeaderboardAndResumesWithoutRedoingRuns) {
  const fs::path d = suiteDir(), out = d / "out";
  fs::remove_all(out);
  const std::string cmd =
      "benchmark '" + (d / "suite.lua").string() + "' --out '" + out.string() + "' --jobs 2";
  const auto r = runHapsim(cmd);
  ASSERT_LE(r.exit_code, 1) << r.err;
  const nlohmann::json lb = readJson(out / "leaderboard.json");
  EXPECT_EQ(lb["runs"], 8);
  EXPECT_EQ(lb["completed"], 8);
  for (const char* p : {"hap", "oracle", "greedy_local", "example_straight"}) {
    ASSERT_TRUE(lb["planners"].contains(p)) << p;
    const nlohmann::json& j = lb["planners"][p];
    EXPECT_EQ(j["runs"], 2) << p;
    EXPECT_EQ(j["ground_truth"], std::string(p) == "oracle") << p;
    const double lo = j["success_ci95"][0], hi = j["success_ci95"][1];
    EXPECT_LE(lo, j["success_rate"].get<double>()) << p;
    EXPECT_GE(hi, j["success_rate"].get<double>()) << p;
    EXPECT_EQ(j["tip_overs"], 0) << p;
  }
  // on open flat ground the oracle drives its own shortest path: SPL close to 1
  const nlohmann::json& oracle = lb["planners"]["oracle"];
  EXPECT_EQ(oracle["reached"], 2);
  EXPECT_GT(oracle["spl_mean"].get<double>(), 0.9);
  EXPECT_LT(oracle["path_ratio_median"].get<double>(), 1.1);
  // 2 of 2 reached: the Wilson interval is [0.34, 1]
  EXPECT_NEAR(oracle["success_ci95"][0].get<double>(), 0.342, 0.001);
  EXPECT_TRUE(lb["tasks"]["north_east"].contains("greedy_local"));
  // every run has the yardstick, whoever drove it
  const nlohmann::json res = readJson(out / "runs" / "east-hap-s1" / "result.json");
  EXPECT_NEAR(res["oracle_length_m"].get<double>(), 3.5, 0.1);  // 4 m less the 0.5 m tolerance
  EXPECT_EQ(res["planner"], "hap");
  EXPECT_EQ(res["ground_truth"], false);
  // the flat table for pandas: a header and one line per run
  const std::string csv = readText(out / "results.csv");
  EXPECT_EQ(csv.rfind("id,group,scenario,seed,set,planner,ground_truth,outcome", 0), 0u) << csv;
  EXPECT_NE(csv.find(",spl,"), std::string::npos);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);
  const std::string html = readText(out / "leaderboard.html");
  EXPECT_NE(html.find("oracle (ground truth)"), std::string::npos);

  // again: nothing to run, the same leaderboard
  const auto again = runHapsim(cmd);
  EXPECT_NE(again.err.find("(0 to run, 8 already done)"), std::string::npos) << again.err;
  EXPECT_EQ(readJson(out / "leaderboard.json"), lb);
}

TEST(Benchmark, ShardsTogetherGiveTheSameNumbers) {
  const fs::path d = suiteDir(), whole = d / "whole", split = d / "split";
  fs::remove_all(whole);
  fs::remove_all(split);
  const std::string base =
      "benchmark '" + (d / "suite.lua").string() + "' --planners oracle,greedy_local --jobs 1 ";
  ASSERT_LE(runHapsim(base + "--out '" + whole.string() + "'").exit_code, 1);
  ASSERT_LE(runHapsim(base + "--out '" + split.string() + "' --shard 1/2").exit_code, 1);
  ASSERT_LE(runHapsim(base + "--out '" + split.string() + "' --shard 2/2").exit_code, 1);
  const nlohmann::json a = readJson(whole / "leaderboard.json");
  const nlohmann::json b = readJson(split / "leaderboard.json");
  EXPECT_EQ(a["completed"], 4);
  for (const char* p : {"oracle", "greedy_local"})
    for (const char* k : {"reached", "success_ci95", "spl_mean", "path_ratio_median",
                          "time_to_goal_s_median", "tip_overs"})
      EXPECT_EQ(a["planners"][p][k], b["planners"][p][k]) << p << " " << k;
}

TEST(Benchmark, BadInputIsExitTwo) {
  const fs::path d = suiteDir();
  auto r = runHapsim("benchmark '" + (d / "suite.lua").string() + "' --planners hap,nope");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--planners nope"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("hap, full_tree"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  std::ofstream(d / "bad.lua") << "return {\n  planners = { 'hap', 'hpa' },\n  tasks = { { name "
                                  "= 'a', scenario = 'flat.lua' } },\n}\n";
  r = runHapsim("benchmark '" + (d / "bad.lua").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("bad.lua:2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'hpa'"), std::string::npos) << r.err;
  std::ofstream(d / "bad_task.lua")
      << "return {\n  planners = { 'hap' },\n  tasks = { { name = 'a', scenario = 'flat.lua', "
         "seed = 3 } },\n}\n";
  r = runHapsim("benchmark '" + (d / "bad_task.lua").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("seed"), std::string::npos) << r.err;
  // the run command's flag too
  r = runHapsim("run '" + (d / "flat.lua").string() + "' --planner nope --no-render --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--planner nope: expected one of hap, full_tree"), std::string::npos)
      << r.err;
}

}  // namespace
