// Scenarios on raster terrain through the real binary: a DEM written at test time (cropped,
// resampled, with a nodata hole) driven to an outcome with a final.png; the shipped Mars Yard
// scenario; raster keys in the schema.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "tests/apps/cli_runner.h"
#include "tests/engine/raster_test_util.h"

namespace fs = std::filesystem;
using hapsim::test::bandOf;
using hapsim::test::RasterSpec;
using hapsim::test::runHapsim;

namespace {

nlohmann::json result(const fs::path& dir) {
  std::ifstream f(dir / "result.json");
  return nlohmann::json::parse(f);
}

std::string writeText(const std::string& name, const std::string& text) {
  const fs::path p = fs::path(testing::TempDir()) / name;
  std::ofstream(p) << text;
  return p.string();
}

// a 40 x 40 m float DEM in UTM metres at 0.5 m, gentle swells 0.4 m high, 100 m above sea level,
// with a 4 x 4 pixel nodata hole near the route
std::string writeDem() {
  const int n = 81;
  RasterSpec s;
  s.width = n;
  s.height = n;
  s.values = bandOf(n, n, [](int c, int r) {
    if (c >= 40 && c < 44 && r >= 38 && r < 42) return -9999.0;
    const double x = (c - 40) * 0.5, y = (40 - r) * 0.5;
    return 100.0 + 0.4 * std::sin(x / 3.0) * std::cos(y / 4.0);
  });
  s.geotransform = std::array<double, 6>{400000, 0.5, 0, 5000000, 0, -0.5};
  s.crs = "EPSG:32632";
  s.nodata = -9999.0;
  const std::string f = (fs::path(testing::TempDir()) / "swells.tif").string();
  hapsim::test::writeRaster(f, s);
  return f;
}

}  // namespace

TEST(RasterScenario, ACroppedResampledDemRunsToTheGoalWithAFinalPng) {
  const std::string dem = writeDem();
  const std::string file = writeText("swells.lua", R"(
return {
  name = "swells",
  seed = 2,
  terrain = { file = ")" + dem + R"(",
              region = { x_min = -8, y_min = -8, x_max = 8, y_max = 8 },
              resample = 0.25 },
  start = { x = -5, y = -5, yaw = 0.78 },
  goal = { x = 5, y = 5 },
  limits = { sim_time_s = 80 },
}
)");
  const fs::path out = fs::path(testing::TempDir()) / "run_swells";
  fs::remove_all(out);
  const auto r =
      runHapsim("run '" + file + "' --out '" + out.string() + "' --quiet --image-size 256");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = result(out);
  EXPECT_EQ(j["outcome"], "reached");
  EXPECT_EQ(j["params"]["terrain"], dem);
  std::ifstream png(out / "final.png", std::ios::binary);
  char sig[4] = {};
  png.read(sig, 4);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
}

TEST(RasterScenario, TheShippedMarsYardScenarioLoadsAndRuns) {
  const std::string file = hapsim::test::sourceDir() + "/scenarios/marsyard.lua";
  const fs::path out = fs::path(testing::TempDir()) / "run_marsyard";
  const auto r = runHapsim("run '" + file + "' --out '" + out.string() +
                           "' --no-render --quiet --set limits.sim_time_s=1");
  EXPECT_EQ(r.exit_code, 1) << r.err;  // a 1 s run ends in timeout
  EXPECT_EQ(result(out)["outcome"], "timeout");
}

TEST(RasterScenario, RasterKeysAreCheckedWithTheirLine) {
  const std::string dem = writeDem();
  struct Case {
    std::string terrain, expect;
  };
  const Case cases[] = {
      {"{ file = '" + dem + "', region = { x_min = 1, y_min = 0, x_max = 0, y_max = 1 } }",
       "bad.lua:3: scenario.terrain.region.x_max = 0: expected a coordinate above x_min"},
      {"{ file = '" + dem + "', size = { x = 5 } }",
       "scenario.terrain.size.y = nil: expected a length (m)"},
      {"{ file = '" + dem + "', height_range = { min = 2, max = 1 } }",
       "scenario.terrain.height_range.max = 1: expected a height above min"},
      {"{ file = '" + dem + "', resample = -1 }", "scenario.terrain.resample = -1"},
      {"{ file = '" + dem + "', region = { x_min = 30, y_min = 0, x_max = 40, y_max = 1 } }",
       "terrain: " + dem + ": region x 30..40, y 0..1 m reaches outside the raster"},
      {"{ generate = { kind = 'flat' }, resample = 0.5 }",
       "scenario.terrain.resample = 0.5: expected no resample: it applies to raster terrain"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.terrain);
    const std::string file =
        writeText("bad.lua", "return {\n  name = 'bad',\n  terrain = " + c.terrain +
                                 ",\n  start = { x = 0, y = 0 },\n"
                                 "  goal = { x = 1, y = 1 },\n}\n");
    const auto r = runHapsim("run '" + file + "' --no-render --quiet --out '" +
                             (fs::path(testing::TempDir()) / "bad_out").string() + "'");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}
