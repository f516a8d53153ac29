// `hapsim terrain info` on rasters: the real binary, its raster flags, its exit codes and one-line
// errors, and the third-party examples in ../shared/terrain against their GDAL metadata.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "tests/apps/cli_runner.h"
#include "tests/engine/raster_test_util.h"

using hapsim::test::bandOf;
using hapsim::test::RasterSpec;
using hapsim::test::runHapsim;
using hapsim::test::scratch;
using hapsim::test::writeRaster;

namespace {

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// an 8 x 6 16-bit PNG: value = 1000 * col + 100 * row
std::string png16() {
  const std::string f = scratch("h16.png");
  RasterSpec s;
  s.width = 8;
  s.height = 6;
  s.values = bandOf(8, 6, [](int c, int r) { return 1000.0 * c + 100.0 * r; });
  s.driver = "PNG";
  s.type = GDT_UInt16;
  writeRaster(f, s);
  return f;
}

}  // namespace

TEST(CliRaster, EsriAsciiInfoJsonReportsTheRasterAndItsNodata) {
  const std::string f = scratch("grid.asc");
  std::ofstream(f) << "ncols 4\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 0.5\n"
                      "NODATA_value -9999\n1 2 3 4\n2 -9999 4 5\n3 4 5 6\n";
  const auto r = runHapsim("terrain info '" + f + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["size_xy"][0].get<double>(), 1.5, 1e-6);
  EXPECT_NEAR(j["size_xy"][1].get<double>(), 1.0, 1e-6);
  EXPECT_NEAR(j["z_min"].get<double>(), 1.0, 1e-6);
  EXPECT_NEAR(j["z_max"].get<double>(), 6.0, 1e-6);
  EXPECT_TRUE(j["grid"].get<bool>());
  EXPECT_EQ(j["raster"]["driver"], "AAIGrid");
  EXPECT_EQ(j["raster"]["nodata_cells"], 1);
  EXPECT_EQ(j["raster"]["nodata"], -9999.0);
  EXPECT_EQ(j["raster"]["pixels"][0], 4);
}

TEST(CliRaster, PngNeedsSizeAndHeightRangeAndTakesThemAsFlags) {
  const std::string f = png16();
  const auto bare = runHapsim("terrain info '" + f + "'");
  EXPECT_EQ(bare.exit_code, 2);
  EXPECT_EQ(lines(bare.err), 1) << bare.err;
  EXPECT_NE(bare.err.find(f), std::string::npos) << bare.err;
  EXPECT_NE(bare.err.find("--size X,Y --height-range MIN,MAX"), std::string::npos) << bare.err;

  const auto r = runHapsim("terrain info '" + f + "' --json --size 7,5 --height-range -1,64.535");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["size_xy"][0].get<double>(), 7.0, 1e-6);
  EXPECT_NEAR(j["size_xy"][1].get<double>(), 5.0, 1e-6);
  EXPECT_NEAR(j["z_min"].get<double>(), -1.0, 1e-6);  // value 0
  EXPECT_NEAR(j["z_max"].get<double>(), -1 + 65.535 * 7500 / 65535, 1e-4);
  EXPECT_EQ(j["raster"]["heights"], "dn");

  // the same with a crop and a resample
  const auto c = runHapsim("terrain info '" + f +
                           "' --json --size 7,5 --z-range 0,1 --region 0,0,3,2 --resample 0.5");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto k = nlohmann::json::parse(c.out);
  // 1 m pixels centred on the file: samples x = 0.5, 1.5, 2.5 and y = 0.5, 1.5 fall inside
  EXPECT_NEAR(k["size_xy"][0].get<double>(), 2.0, 1e-6);
  EXPECT_NEAR(k["size_xy"][1].get<double>(), 1.0, 1e-6);
  EXPECT_NEAR(k["grid_dx"].get<double>(), 0.5, 1e-9);
  EXPECT_EQ(k["raster"]["window"][2], 3);
  EXPECT_EQ(k["raster"]["window"][3], 2);
}

TEST(CliRaster, BadFilesAndFlagsExitTwoWithOneLine) {
  const std::string corrupt = scratch("corrupt.tif");
  std::ofstream(corrupt) << "II*\0garbage";
  const std::string f = png16();
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"'" + corrupt + "'", "cannot read ("},
      {"'" + scratch("missing.tif") + "'", "no such file"},
      {"'" + f + "' --size 7 --height-range 0,1", "--size '7'; expected x,y in metres"},
      {"'" + f + "' --size 7,5 --height-range 0,1 --region 1,2,3", "--region '1,2,3'"},
      {"'" + f + "' --size 7,5 --height-range 0,1 --region 0,0,9,1", "reaches outside the raster"},
      {"'" + f + "' --size 7,5 --height-range 1,0", "expected finite min < max"},
      {"'" + f + "' --size 7,5 --height-range 0,1 --resample 0", "resample 0 m"},
      {"'" + f + "' --size 7,5 --height-range 0,1 --up-axis y", "up_axis applies to mesh files"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const auto r = runHapsim("terrain info " + c.args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
}

// --- ../shared/terrain: extent and heights against the file's metadata --------------------------

namespace {

struct Example {
  const char* file;
  const char* flags;
  double size_x, size_y;  // m
  double z_min, z_max;    // m
  double tol_xy;          // m
};

// Extents: samples at pixel centres, so (pixels - 1) x pixel size from gdalinfo; for the degree
// rasters, the distance between the first and last pixel centres on the centre row / column in
// an azimuthal equidistant projection about the file's centre (GDAL/PROJ, computed once with
// osgeo.osr), which the local frame must match within 0.01%. Heights: gdalinfo -mm computed
// min/max without nodata (the stored STATISTICS_* of dem_squared and dem_unfinished are stale).
// Images: the scale their worlds give (Gazebo's bowl world: <size>129 129 10</size>;
// Verti-Bench configN: length = width = 64.5, max_height 16, 9.6, 4.8) and their pixel range.
constexpr Example kExamples[] = {
    {"erc-marsyard-2022/marsyard2022_terrain_hm.tif", "", 256 * 0.194552529182879,
     256 * 0.194552529182879, 0.014433361262348822, 4.820803273566031, 1e-4},
    {"gz-common-dems/dem_moon.tif", "", 32 * 2.426609848484849, 32 * 2.426609848484849,
     -212.29615783691406, -205.44009399414062, 1e-4},
    {"gz-common-dems/dem_nodata.dem", "", 64 * 150.923076923076934, 64 * 216.0, 682, 2932, 1e-3},
    {"gz-common-dems/dem_landscape.tif", "", 88276.18, 110466.145, -4.732468605041504,
     921.4481201171875, 9},
    {"gz-common-dems/dem_portrait.tif", "", 88010.02, 110800.216, -6.263335227966309,
     920.762939453125, 9},
    {"gz-common-dems/dem_squared.tif", "", 3123.621, 3946.530, 65.35829162597656, 318.4411315917969,
     0.4},
    {"gz-common-dems/dem_unfinished.tif", "", 85816.96, 107713.487, -10, 1909, 9},
    {"gz-common-dems/heightmap_bowl.png", "--size 129,129 --height-range 0,10", 129, 129, 0,
     10.0 * 254 / 255, 1e-4},
    {"verti-bench-worlds/Worlds/1.bmp", "--size 64.5,64.5 --height-range 0,16", 64.5, 64.5,
     16.0 * 5 / 255, 16.0 * 106 / 255, 1e-4},
    {"verti-bench-worlds/Worlds/3.bmp", "--size 64.5,64.5 --height-range 0,9.6", 64.5, 64.5,
     9.6 * 1 / 255, 9.6 * 104 / 255, 1e-4},
    {"verti-bench-worlds/Worlds/5.bmp", "--size 64.5,64.5 --height-range 0,4.8", 64.5, 64.5, 0,
     4.8 * 109 / 255, 1e-4},
};

}  // namespace

TEST(CliRaster, SharedExamplesMatchTheirMetadata) {
  const std::string root = hapsim::test::sourceDir() + "/../shared/terrain/";
  int seen = 0;
  for (const Example& e : kExamples) {
    const std::string f = root + e.file;
    if (!std::filesystem::exists(f)) continue;
    ++seen;
    SCOPED_TRACE(e.file);
    const auto r = runHapsim("terrain info '" + f + "' --json " + e.flags);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(j["size_xy"][0].get<double>(), e.size_x, e.tol_xy);
    EXPECT_NEAR(j["size_xy"][1].get<double>(), e.size_y, e.tol_xy);
    EXPECT_NEAR(j["z_min"].get<double>(), e.z_min, 1e-4);
    EXPECT_NEAR(j["z_max"].get<double>(), e.z_max, 1e-4);
    EXPECT_TRUE(j["grid"].get<bool>());
  }
  if (seen == 0) GTEST_SKIP() << root << " is not here";
}
