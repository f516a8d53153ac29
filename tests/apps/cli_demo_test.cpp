#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/apps/cli_runner.h"

using hapsim::test::runHapsim;

namespace {

nlohmann::json readJson(const std::string& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
}

}  // namespace

TEST(CliDemo, RunsTheDefaultScenarioToTheGoalAndWritesTheRunFolder) {
  const std::string out = testing::TempDir() + "demo_a";
  const auto r = runHapsim("demo --quiet --no-render --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto j = readJson(out + "/result.json");
  EXPECT_EQ(j["outcome"], "reached");
  EXPECT_EQ(j["scenario"], "demo");
  EXPECT_GT(j["path_length_m"].get<double>(), 15.0);
  for (const char* f : {"trajectory.csv", "planner.csv", "events.jsonl", "scenario.lua"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  EXPECT_FALSE(std::filesystem::exists(out + "/result.json.tmp"));
}

TEST(CliDemo, TwoProcessesGiveTheSameFinalStateAndTrajectoryHashes) {
  const std::string a = testing::TempDir() + "demo_b", b = testing::TempDir() + "demo_c";
  ASSERT_EQ(runHapsim("demo --quiet --no-render --out '" + a + "'").exit_code,
            runHapsim("demo --quiet --no-render --out '" + b + "'").exit_code);
  const auto ja = readJson(a + "/result.json"), jb = readJson(b + "/result.json");
  EXPECT_EQ(ja["final_state_hash"], jb["final_state_hash"]);
  EXPECT_EQ(ja["trajectory_hash"], jb["trajectory_hash"]);
  EXPECT_EQ(ja["final_state_hash"].get<std::string>().size(), 16u);
}

TEST(CliBenchPhysics, PrintsStepsPerSecondAndRatios) {
  const auto r = runHapsim("bench physics --json --sim-s 0.5 --repeats 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["cases"].size(), 7u);
  EXPECT_GT(j["rtf_gjk"].get<double>(), 0.0);
  EXPECT_GT(j["rtf_analytic"].get<double>(), 0.0);
  EXPECT_NEAR(j["analytic_over_gjk"].get<double>(),
              j["rtf_analytic"].get<double>() / j["rtf_gjk"].get<double>(), 1e-9);
  EXPECT_GT(j["heightfield_over_mesh"].get<double>(), 0.0);
  for (const auto& c : j["cases"]) {
    EXPECT_EQ(c["steps"].get<long>(), 120) << c["name"];
    // contact generation is part of every step
    EXPECT_GT(c["contacts_us_per_step"].get<double>(), 0.0) << c["name"];
  }
  EXPECT_EQ(j["cases"][0]["wheel_contact"], "gjk");
  EXPECT_EQ(j["cases"][1]["wheel_contact"], "analytic");
}
