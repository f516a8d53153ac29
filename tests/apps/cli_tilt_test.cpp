#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/apps/cli_runner.h"

using hapsim::test::runHapsim;

namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(CliTilt, JsonHasTheMeasuredAndAnalyticAnglesAndTheResolvedVehicle) {
  const auto r = runHapsim("tilt --json --mu 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"tip_deg", "tip_analytic_deg", "pitch_over_deg", "pitch_over_analytic_deg"})
    EXPECT_TRUE(j.at(k).is_number()) << k;
  ASSERT_EQ(j.at("climb").size(), 1u);
  EXPECT_DOUBLE_EQ(j["climb"][0]["mu"].get<double>(), 0.5);
  EXPECT_NEAR(j["climb"][0]["measured_deg"].get<double>(),
              j["climb"][0]["analytic_deg"].get<double>(), 1.0);
  EXPECT_EQ(j["vehicle"]["name"], "scout2");
  EXPECT_NEAR(j["tip_deg"].get<double>(), j["tip_analytic_deg"].get<double>(), 1.0);
}

TEST(CliTilt, AVehicleFileChangesTheResult) {
  const std::string f =
      writeTemp("high_com.lua", "return { preset = 'scout2', com_height = 0.32 }\n");
  const auto r = runHapsim("tilt --json --mu 0.5 --vehicle '" + f + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["vehicle"]["com_height"].get<double>(), 0.32);
  EXPECT_LT(j["tip_deg"].get<double>(), 50.0);
}

TEST(CliTilt, AMisspelledKeyIsExitTwoWithFileLineAndKey) {
  const std::string f = writeTemp("typo.lua", "return {\n  mass = 70,\n  wheel_radus = 0.2,\n}\n");
  const auto r = runHapsim("tilt --vehicle '" + f + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("typo.lua:3:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("wheel_radus"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(CliTilt, AnOutOfRangeValueNamesTheFieldAndTheExpectation) {
  const std::string f = writeTemp("neg.lua", "return {\n  wheel_radius = -0.1,\n}\n");
  const auto r = runHapsim("tilt --vehicle '" + f + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("neg.lua:2: vehicle.wheel_radius = -0.1: expected a number in"),
            std::string::npos)
      << r.err;
}

TEST(CliTilt, ASyntaxErrorIsExitTwo) {
  const std::string f = writeTemp("syntax.lua", "return { mass = }\n");
  const auto r = runHapsim("tilt --vehicle '" + f + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("syntax.lua:1:"), std::string::npos) << r.err;
}

TEST(CliTilt, AnEndlessLoopIsAnErrorNotAHang) {
  const std::string f = writeTemp("loop.lua", "while true do end\n");
  const auto r = runHapsim("tilt --vehicle '" + f + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("instruction budget"), std::string::npos) << r.err;
}
