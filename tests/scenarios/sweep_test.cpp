// hapsim sweep through the real binary: expansion, results.jsonl, resume, shards, bad input.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/apps/cli_runner.h"
#include "tests/scenarios/tiny_inputs.h"

namespace fs = std::filesystem;
using hapsim::test::runHapsim;

namespace {

fs::path sweepDir() {
  const fs::path d = fs::path(testing::TempDir()) / "sweep_case";
  fs::create_directories(d);
  hapsim::test::writeFlatScenario(d / "flat.lua");
  std::ofstream(d / "sweep.lua") << R"(
return {
  name = "tiny",
  runs = { { scenario = "flat.lua", label = "east", seeds = { 1, 2 } } },
  grid = { scenarios = { "flat.lua" }, params = { ["goal.y"] = { 1, -1 } }, seeds = { 5 } },
}
)";
  return d;
}

std::vector<nlohmann::json> results(const fs::path& out) {
  std::vector<nlohmann::json> rows;
  std::ifstream f(out / "results.jsonl");
  for (std::string line; std::getline(f, line);) rows.push_back(nlohmann::json::parse(line));
  return rows;
}

TEST(Sweep, RunsEveryCombinationAndResumesWithoutRedoingRuns) {
  const fs::path d = sweepDir(), out = d / "out_all";
  fs::remove_all(out);
  const auto r =
      runHapsim("sweep '" + (d / "sweep.lua").string() + "' --out '" + out.string() + "' --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto rows = results(out);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0]["id"], "east-s1");
  EXPECT_EQ(rows[1]["id"], "east-s2");
  EXPECT_EQ(rows[2]["set"]["goal.y"], "1");  // grid values in the order the script lists them
  EXPECT_EQ(rows[3]["set"]["goal.y"], "-1");
  for (const auto& row : rows) EXPECT_EQ(row["outcome"], "reached") << row.dump();
  EXPECT_NE(r.out.find("reached 4 of 4"), std::string::npos) << r.out;

  const auto again =
      runHapsim("sweep '" + (d / "sweep.lua").string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_NE(again.err.find("0 to run, 4 already done"), std::string::npos) << again.err;
}

// --set goes after every run's own set, and the folder keeps it: resuming with another is refused
TEST(Sweep, SetReachesEveryRunAndTheFolderKeepsIt) {
  const fs::path d = sweepDir(), out = d / "out_set";
  fs::remove_all(out);
  const std::string sweep =
      "sweep '" + (d / "sweep.lua").string() + "' --out '" + out.string() + "' --jobs 2";
  const std::string set = " --set limits.sim_time_s=2 --set vehicle.wheel_contact=analytic";
  const auto r = runHapsim(sweep + set);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto rows = results(out);
  ASSERT_EQ(rows.size(), 4u);
  for (const auto& row : rows) {
    EXPECT_EQ(row["set"]["vehicle.wheel_contact"], "analytic") << row.dump();
    EXPECT_EQ(row["set"]["limits.sim_time_s"], "2") << row.dump();
  }
  std::ifstream f(out / "runs" / "east-s1" / "result.json");
  const nlohmann::json res = nlohmann::json::parse(f);
  EXPECT_EQ(res["params"]["vehicle"]["wheel_contact"], "analytic");
  EXPECT_LE(res["sim_time_s"].get<double>(), 2.0 + 1e-9);

  const auto other = runHapsim(sweep + " --set limits.sim_time_s=3");
  EXPECT_EQ(other.exit_code, 2) << other.out;
  EXPECT_NE(other.err.find("set.txt"), std::string::npos) << other.err;
  EXPECT_EQ(runHapsim(sweep).exit_code, 2);  // none at all is another set too
  const auto same = runHapsim(sweep + set);
  EXPECT_EQ(same.exit_code, 0) << same.err;
  EXPECT_NE(same.err.find("0 to run, 4 already done"), std::string::npos) << same.err;
}

// --seeds replaces the script's seeds in every group, in the script's group order; the Slurm
// script carries it, and a seed given twice is bad input
TEST(Sweep, SeedsReplaceEveryGroupsSeeds) {
  const fs::path d = sweepDir(), out = d / "out_seeds";
  fs::remove_all(out);
  const std::string sweep =
      "sweep '" + (d / "sweep.lua").string() + "' --out '" + out.string() + "' --jobs 2";
  const auto r = runHapsim(sweep + " --seeds 9");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto rows = results(out);
  ASSERT_EQ(rows.size(), 3u);  // the three groups, once each
  EXPECT_EQ(rows[0]["id"], "east-s9");
  EXPECT_EQ(rows[1]["set"]["goal.y"], "1");
  EXPECT_EQ(rows[2]["set"]["goal.y"], "-1");
  for (const auto& row : rows) EXPECT_EQ(row["seed"], 9) << row.dump();

  const fs::path slurm = d / "out_seeds_slurm";
  fs::remove_all(slurm);
  const auto emit = runHapsim("sweep '" + (d / "sweep.lua").string() + "' --out '" +
                              slurm.string() + "' --seeds 4,5 --emit-sbatch 2");
  ASSERT_EQ(emit.exit_code, 0) << emit.err;
  EXPECT_NE(emit.err.find("6 runs in 2 shards"), std::string::npos) << emit.err;
  std::ifstream f(slurm / "slurm" / "array.sbatch");
  const std::string script((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(script.find("--seeds 4,5"), std::string::npos) << script;

  const auto twice = runHapsim(sweep + " --seeds 3,3");
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("--seeds: seed 3 is given twice"), std::string::npos) << twice.err;
  EXPECT_EQ(runHapsim(sweep + " --seeds 4,x").exit_code, 2);
}

TEST(Sweep, TwoShardsTogetherCoverTheSweepOnce) {
  const fs::path d = sweepDir(), out = d / "out_shards";
  fs::remove_all(out);
  const std::string base =
      "sweep '" + (d / "sweep.lua").string() + "' --out '" + out.string() + "' --jobs 1 ";
  EXPECT_EQ(runHapsim(base + "--shard 1/2").exit_code, 0);           // its runs completed
  EXPECT_EQ(runHapsim(base + "--shard 1/2 --strict").exit_code, 1);  // half the sweep is missing
  EXPECT_EQ(results(out).size(), 2u);
  EXPECT_EQ(runHapsim(base + "--shard 2/2").exit_code, 0);
  EXPECT_EQ(results(out).size(), 4u);
}

TEST(Sweep, BadInputIsExitTwo) {
  const fs::path d = sweepDir();
  std::ofstream(d / "bad.lua") << "return { runs = { { scenario = 'nope.lua' } } }\n";
  const auto r = runHapsim("sweep '" + (d / "bad.lua").string() + "' --out '" +
                           (d / "out_bad").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nope.lua"), std::string::npos) << r.err;
  EXPECT_EQ(runHapsim("sweep '" + (d / "sweep.lua").string() + "' --shard 3/2").exit_code, 2);
}

TEST(Sweep, ATypoInARunsSetIsFoundBeforeAnyRunStarts) {
  const fs::path d = sweepDir(), out = d / "out_typo";
  fs::remove_all(out);
  std::ofstream(d / "typo.lua") << R"(
return {
  name = "typo",
  runs = { { scenario = "flat.lua", label = "bad", set = { ["planner.slope_max_dge"] = 18 } } },
}
)";
  const auto r =
      runHapsim("sweep '" + (d / "typo.lua").string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("run bad-s1:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did you mean 'slope_max_deg'?"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Sweep, ACorruptedResultIsRunAgainNotCounted) {
  const fs::path d = sweepDir(), out = d / "out_corrupt";
  fs::remove_all(out);
  const std::string cmd =
      "sweep '" + (d / "sweep.lua").string() + "' --out '" + out.string() + "' --jobs 2";
  ASSERT_EQ(runHapsim(cmd).exit_code, 0);
  std::ofstream(out / "runs" / "east-s2" / "result.json", std::ios::trunc) << "{\"outc";
  const auto again = runHapsim(cmd);
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("1 to run, 3 already done"), std::string::npos) << again.err;
  EXPECT_EQ(results(out).size(), 4u);
}

TEST(Sweep, TwoSweepsNeverWriteOneFolder) {
  const fs::path d = sweepDir(), out = d / "out_locked";
  fs::remove_all(out);
  fs::create_directories(out);
  std::ofstream(out / ".hapsim") << "";
  // a sweep that holds the folder: flock(1) keeps .lock while it sleeps
  const std::string lock = (out / ".lock").string();
  ASSERT_EQ(std::system(("flock '" + lock + "' sleep 5 & sleep 0.5").c_str()), 0);
  const auto r =
      runHapsim("sweep '" + (d / "sweep.lua").string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("another hapsim sweep"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "runs"));
}

TEST(Sweep, KillingTheSweepEndsItsRuns) {
  const fs::path d = sweepDir(), out = d / "out_killed";
  fs::remove_all(out);
  std::ofstream(d / "long.lua") << R"(
return {
  terrain = { generate = { kind = "flat", size = 12 } },
  start = { x = -2, y = 0 }, goal = { x = 2, y = 0 },
  tick_every_s = 0.05,
  on_tick = function(sim) for i = 1, 3e6 do end end,  -- slow in wall time, not in sim time
}
)";
  std::ofstream(d / "long_sweep.lua") << "return { name = 'long', runs = { { scenario = "
                                         "'long.lua', seeds = { 1, 2 } } } }\n";
  const std::string marker = out.string();
  const std::string start = "'" HAPSIM_BINARY "' sweep '" + (d / "long_sweep.lua").string() +
                            "' --out '" + marker + "' --jobs 2 >/dev/null 2>&1 & echo $! > '" +
                            (d / "sweep.pid").string() + "'";
  ASSERT_EQ(std::system(start.c_str()), 0);
  auto runs = [&] {
    // "[-]-out": the pattern matches the runs' command lines but not this shell's
    return std::system(("pgrep -f -- '[-]-out " + marker + "/runs/' >/dev/null").c_str()) == 0;
  };
  for (int i = 0; i < 100 && !runs(); ++i) std::system("sleep 0.1");
  ASSERT_TRUE(runs()) << "the sweep started no runs";
  std::ifstream pid_file(d / "sweep.pid");
  std::string pid;
  pid_file >> pid;
  ASSERT_EQ(std::system(("kill -9 " + pid).c_str()), 0);
  for (int i = 0; i < 50 && runs(); ++i) std::system("sleep 0.1");
  EXPECT_FALSE(runs()) << "runs outlived their sweep";
}

}  // namespace
