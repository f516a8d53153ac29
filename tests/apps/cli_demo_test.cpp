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

TEST(CliDemo, WritesARunFolderAndReachesTheGoal) {
  const std::string out = testing::TempDir() + "demo_a";
  const auto r = runHapsim("demo --quiet --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto j = readJson(out + "/result.json");
  EXPECT_EQ(j["outcome"], "reached");
  EXPECT_GT(j["path_length_m"].get<double>(), 30.0);
  EXPECT_TRUE(std::filesystem::exists(out + "/trajectory.csv"));
  EXPECT_FALSE(std::filesystem::exists(out + "/result.json.tmp"));
  std::ifstream csv(out + "/trajectory.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,x,y,z,roll,pitch,yaw,v,omega,ltr");
}

TEST(CliDemo, TwoProcessesGiveTheSameFinalStateAndTrajectoryHashes) {
  const auto a = runHapsim("demo --json --out '" + testing::TempDir() + "demo_b'");
  const auto b = runHapsim("demo --json --out '" + testing::TempDir() + "demo_c'");
  ASSERT_EQ(a.exit_code, b.exit_code);
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["final_state_hash"], jb["final_state_hash"]);
  EXPECT_EQ(ja["trajectory_hash"], jb["trajectory_hash"]);
  EXPECT_EQ(ja["final_state_hash"].get<std::string>().size(), 16u);
}

TEST(CliDemo, AMissingTerrainIsExitTwoNamingTheFile) {
  const auto r = runHapsim("demo --quiet --terrain /nonexistent/t.ply --out '" + testing::TempDir() + "demo_d'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/t.ply"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(testing::TempDir() + "demo_d/result.json"));
}

TEST(CliBenchPhysics, PrintsStepsPerSecondAndRatios) {
  const auto r = runHapsim("bench physics --json --sim-s 0.5 --repeats 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["cases"].size(), 4u);
  EXPECT_GT(j["rtf_default"].get<double>(), 0.0);
  EXPECT_GT(j["heightfield_over_mesh"].get<double>(), 0.0);
  for (const auto& c : j["cases"]) EXPECT_EQ(c["steps"].get<long>(), 120) << c["name"];
}
