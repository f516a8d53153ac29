// Raster terrains: every format and trap (8/16-bit images with a given scale, float GeoTIFF, ESRI
// ASCII, nodata, degrees, non-square pixels, crops, resampling, corrupt files), on rasters written
// at test time; plus the third-party examples in ../shared/terrain when they are there.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/input_error.h"
#include "engine/terrain_io.h"
#include "engine/terrain_raster.h"
#include "engine/terrain_shape.h"
#include "engine/terrain_stats.h"
#include "tests/engine/raster_test_util.h"
#include "tests/engine/terrain_test_util.h"

using namespace hapsim::engine;
using hapsim::InputError;
using hapsim::test::bandOf;
using hapsim::test::RasterSpec;
using hapsim::test::scratchDir;
using hapsim::test::writeRaster;

namespace {

std::string scratch(const std::string& name) { return (scratchDir() / name).string(); }

// loads `path`, expecting an InputError whose message names the file and contains `what`
void expectError(const std::string& path, const std::string& what,
                 const TerrainLoadOptions& opt = {}) {
  try {
    loadTerrain(path, opt);
    ADD_FAILURE() << path << ": loaded, expected an error containing '" << what << "'";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

// true when one of t's warnings contains `text`
bool hasWarning(const Terrain& t, const std::string& text) {
  for (const auto& w : t.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

TerrainLoadOptions imageOptions(double sx, double sy, double zmin, double zmax) {
  TerrainLoadOptions o;
  o.raster.size = Eigen::Vector2d(sx, sy);
  o.raster.height_range = Eigen::Vector2d(zmin, zmax);
  return o;
}

// local position of pixel (c, r) in a w x h raster with spacing dx, dy (north-up, centred)
Eigen::Vector2d pixelXY(int c, int r, int w, int h, double dx, double dy) {
  return {(c - (w - 1) / 2.0) * dx, ((h - 1) / 2.0 - r) * dy};
}

// a UTM-metre geotransform with its top-left corner at (500000, 4000000)
std::array<double, 6> utm(double dx, double dy) { return {500000, dx, 0, 4000000, 0, -dy}; }

}  // namespace

// --- images: the metric scale comes from the user (Gazebo's <size>) ------------------------------

TEST(RasterImage, Png8MapsZeroAndFullScaleOntoHeightRangeAndTheTopRowIsNorth) {
  RasterSpec s;
  s.width = 3;
  s.height = 2;
  s.values = {{0, 51, 255,  // top row: the largest y
               102, 153, 204}};
  s.driver = "PNG";
  s.type = GDT_Byte;
  const std::string f = scratch("eight.png");
  writeRaster(f, s);
  const Terrain t = loadTerrain(f, imageOptions(4.0, 2.0, 1.0, 6.1));
  ASSERT_TRUE(t.grid);
  const HeightGrid& g = *t.grid;
  EXPECT_EQ(g.nx, 3);
  EXPECT_EQ(g.ny, 2);
  EXPECT_DOUBLE_EQ(g.dx, 2.0);  // the samples span size: 4 m over 2 gaps
  EXPECT_DOUBLE_EQ(g.dy, 2.0);
  EXPECT_DOUBLE_EQ(g.origin.x(), -2.0);
  EXPECT_DOUBLE_EQ(g.origin.y(), -1.0);
  EXPECT_FLOAT_EQ(g.at(0, 1), 1.0f);  // value 0 -> min, at the north-west corner
  EXPECT_FLOAT_EQ(g.at(2, 1), 6.1f);  // 255 -> max
  EXPECT_FLOAT_EQ(g.at(1, 1), 1.0f + 5.1f * 51 / 255);
  EXPECT_FLOAT_EQ(g.at(0, 0), 1.0f + 5.1f * 102 / 255);  // bottom row: y = -1
  EXPECT_EQ(t.ground.vertices.size(), 6u);
  EXPECT_EQ(t.ground.triangles.size(), 4u);
  ASSERT_TRUE(t.raster);
  EXPECT_EQ(t.raster->driver, "PNG");
  EXPECT_EQ(t.raster->heights, "dn");
  EXPECT_TRUE(t.warnings.empty());
}

TEST(RasterImage, Png16KeepsSixteenBitsOfHeight) {
  RasterSpec s;
  s.width = 2;
  s.height = 2;
  s.values = {{0, 65535, 32768, 32769}};
  s.driver = "PNG";
  s.type = GDT_UInt16;
  const std::string f = scratch("sixteen.png");
  writeRaster(f, s);
  const Terrain t = loadTerrain(f, imageOptions(1.0, 1.0, 0.0, 10.0));
  ASSERT_TRUE(t.grid);
  EXPECT_FLOAT_EQ(t.grid->at(1, 1), 10.0f);
  EXPECT_NEAR(t.grid->at(0, 0), 10.0 * 32768 / 65535, 1e-5);
  // one 16-bit step (0.15 mm here) survives: an 8-bit reading would merge the two
  EXPECT_NEAR(t.grid->at(1, 0) - t.grid->at(0, 0), 10.0 / 65535, 2e-6);
}

TEST(RasterImage, WithoutSizeOrHeightRangeIsRefusedNamingWhatIsMissing) {
  RasterSpec s;
  s.width = 4;
  s.height = 4;
  s.values = bandOf(4, 4, [](int c, int r) { return c + r; });
  s.driver = "PNG";
  s.type = GDT_Byte;
  const std::string f = scratch("noscale.png");
  writeRaster(f, s);
  expectError(f, "expected size = {x, y} (m) and height_range = {min, max} (m)");
  TerrainLoadOptions only_size;
  only_size.raster.size = Eigen::Vector2d(3, 3);
  expectError(f, "expected height_range", only_size);
}

TEST(RasterImage, Bmp8GreyPaletteReadsAsGreyValues) {
  RasterSpec s;
  s.width = 3;
  s.height = 3;
  // palette index i is grey 255 - i: a reader using the indices as heights gets them upside down
  for (int i = 0; i < 256; ++i) {
    const auto g = static_cast<short>(255 - i);
    s.palette.push_back({g, g, g, 255});
  }
  s.values = bandOf(3, 3, [](int c, int r) { return c == 2 && r == 0 ? 0 : 255; });
  s.driver = "BMP";
  s.type = GDT_Byte;
  const std::string f = scratch("grey.bmp");
  writeRaster(f, s);
  const Terrain t = loadTerrain(f, imageOptions(2.0, 2.0, 0.0, 2.55));
  ASSERT_TRUE(t.grid);
  EXPECT_FLOAT_EQ(t.grid->at(2, 2), 2.55f);  // index 0 = white = full scale, north-east
  EXPECT_FLOAT_EQ(t.grid->at(0, 0), 0.0f);
}

TEST(RasterImage, ColourIsRefusedGreyRgbIsAccepted) {
  RasterSpec s;
  s.width = 2;
  s.height = 2;
  s.driver = "PNG";
  s.type = GDT_Byte;
  s.interp = {GCI_RedBand, GCI_GreenBand, GCI_BlueBand};
  s.values = {{10, 20, 30, 40}, {11, 20, 30, 40}, {10, 20, 29, 40}};  // grey within 1 DN
  const std::string grey = scratch("grey_rgb.png");
  writeRaster(grey, s);
  const Terrain t = loadTerrain(grey, imageOptions(1, 1, 0, 255));
  EXPECT_FLOAT_EQ(t.grid->at(0, 1), 10.0f);  // the red channel, as Gazebo reads it
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_NE(t.warnings[0].find("red channel"), std::string::npos);

  s.values[2][3] = 200;
  const std::string colour = scratch("colour.png");
  writeRaster(colour, s);
  expectError(colour, "colour image: pixel (1, 1) is RGB 40, 40, 200; expected a greyscale",
              imageOptions(1, 1, 0, 1));

  RasterSpec p;
  p.width = 2;
  p.height = 2;
  p.values = {{0, 1, 1, 0}};
  p.driver = "PNG";
  p.type = GDT_Byte;
  p.palette = {{0, 0, 0, 255}, {255, 0, 0, 255}};
  const std::string pal = scratch("palette.png");
  writeRaster(pal, p);
  expectError(pal, "colour palette: pixel (1, 0) is entry 1 = RGB 255, 0, 0",
              imageOptions(1, 1, 0, 1));
}

TEST(RasterImage, HeightRangeOnAFloatRasterIsRefused) {
  RasterSpec s;
  s.width = 2;
  s.height = 2;
  s.values = {{1, 2, 3, 4}};
  s.geotransform = utm(1, 1);
  const std::string f = scratch("float_hr.tif");
  writeRaster(f, s);
  expectError(f, "height_range applies to unsigned 8/16-bit images; this band is Float32",
              imageOptions(1, 1, 0, 1));
}

// --- DEMs: georeferenced, heights in the band --------------------------------------------------

TEST(RasterDem, FloatGeoTiffInUtmMetres) {
  RasterSpec s;
  s.width = 5;
  s.height = 4;
  s.values = bandOf(5, 4, [](int c, int r) { return 100.0 + 0.5 * c - 0.25 * r; });
  s.geotransform = utm(0.5, 0.5);
  s.crs = "EPSG:32633";
  const std::string f = scratch("utm.tif");
  writeRaster(f, s);
  const Terrain t = loadTerrain(f);
  ASSERT_TRUE(t.grid);
  const HeightGrid& g = *t.grid;
  EXPECT_EQ(g.nx, 5);
  EXPECT_EQ(g.ny, 4);
  EXPECT_DOUBLE_EQ(g.dx, 0.5);
  EXPECT_DOUBLE_EQ(g.dy, 0.5);
  EXPECT_DOUBLE_EQ(g.origin.x(), -1.0);  // samples at pixel centres, centred on the file
  EXPECT_DOUBLE_EQ(g.origin.y(), -0.75);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 5; ++c) EXPECT_FLOAT_EQ(g.at(c, 3 - r), 100.0f + 0.5f * c - 0.25f * r);
  ASSERT_TRUE(t.raster);
  EXPECT_EQ(t.raster->crs, "WGS 84 / UTM zone 33N");
  EXPECT_EQ(t.raster->heights, "values");
  EXPECT_DOUBLE_EQ(t.raster->map_centre.x(), 500001.25);  // the file's centre
  EXPECT_DOUBLE_EQ(t.raster->map_centre.y(), 3999999.0);
  EXPECT_TRUE(t.warnings.empty());
}

TEST(RasterDem, FeetAreConvertedBothWays) {
  RasterSpec s;
  s.width = 3;
  s.height = 3;
  s.values = bandOf(3, 3, [](int, int) { return 100.0; });
  s.geotransform = std::array<double, 6>{6000000, 10, 0, 2000000, 0, -10};
  s.crs = "EPSG:2229";  // NAD83 / California zone 5 (ftUS)
  s.unit = "ft";
  const std::string f = scratch("feet.tif");
  writeRaster(f, s);
  const Terrain t = loadTerrain(f);
  EXPECT_NEAR(t.grid->dx, 10 * 1200.0 / 3937.0, 1e-9);
  EXPECT_NEAR(t.grid->at(1, 1), 30.48, 1e-4);
}

TEST(RasterDem, EsriAsciiWithCellsizeAndNodataFilledFromAPlane) {
  // a plane z = 0.5 x + 0.25 y with a 3 x 3 hole: a membrane fill of a plane is the plane
  const int n = 9;
  std::string text =
      "ncols 9\nnrows 9\nxllcorner 1000\nyllcorner 2000\ncellsize 2\n"
      "NODATA_value -9999\n";
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      const bool hole = c >= 3 && c <= 5 && r >= 3 && r <= 5;
      const Eigen::Vector2d p = pixelXY(c, r, n, n, 2, 2);
      text += hole ? std::string("-9999") : std::to_string(10 + 0.5 * p.x() + 0.25 * p.y());
      text += c + 1 < n ? " " : "\n";
    }
  }
  const std::string f = hapsim::test::writeScratch("plane.asc", text);
  const Terrain t = loadTerrain(f);
  ASSERT_TRUE(t.grid);
  EXPECT_DOUBLE_EQ(t.grid->dx, 2.0);
  EXPECT_EQ(t.raster->driver, "AAIGrid");
  EXPECT_EQ(t.raster->nodata_cells, 9);
  EXPECT_EQ(t.raster->nodata, -9999.0);
  for (int iy = 0; iy < n; ++iy)
    for (int ix = 0; ix < n; ++ix) {
      const double x = t.grid->origin.x() + ix * t.grid->dx,
                   y = t.grid->origin.y() + iy * t.grid->dy;
      EXPECT_NEAR(t.grid->at(ix, iy), 10 + 0.5 * x + 0.25 * y, 1e-3) << ix << ", " << iy;
    }
  EXPECT_TRUE(hasWarning(t, "filled 9 of 81 (11.1%) nodata cells (declared nodata -9999)"));
}

TEST(RasterDem, NodataIsNeverAHeightDeclaredOrNot) {
  // Int16 with -32768 voids and nothing declared (as SRTM and Gazebo's dem_unfinished)
  RasterSpec s;
  s.width = 6;
  s.height = 6;
  s.type = GDT_Int16;
  s.values = bandOf(6, 6, [](int c, int r) { return (c + r) % 5 == 0 ? -32768 : 700 + c + r; });
  s.geotransform = utm(30, 30);
  s.crs = "EPSG:32610";
  const std::string f = scratch("voids.tif");
  writeRaster(f, s);
  const Terrain t = loadTerrain(f);
  const TerrainStats st = terrainStats(t);
  EXPECT_GE(st.z_min, 701.0);
  EXPECT_LE(st.z_max, 710.0);
  EXPECT_EQ(t.raster->nodata, -32768.0);
  EXPECT_TRUE(hasWarning(t, "value -32768, a nodata sentinel the file does not declare"));

  // Float32 with its nodata declared, and a NaN
  RasterSpec d = s;
  d.type = GDT_Float32;
  d.nodata = -3.4028234663852886e+38;
  d.values = bandOf(6, 6, [](int c, int r) {
    return c == 2 && r == 2 ? -3.4028234663852886e+38 : c == 4 && r == 1 ? NAN : 5.0 + 0.1 * c;
  });
  const std::string g = scratch("declared.tif");
  writeRaster(g, d);
  const Terrain u = loadTerrain(g);
  const TerrainStats su = terrainStats(u);
  EXPECT_GE(su.z_min, 5.0 - 1e-6);
  EXPECT_LE(su.z_max, 5.5 + 1e-6);
  EXPECT_EQ(u.raster->nodata_cells, 2);
}

TEST(RasterDem, SentinelsBesidesTheDeclaredNodataAreNodataToo) {
  RasterSpec s;
  s.width = 4;
  s.height = 4;
  s.type = GDT_Int16;
  s.nodata = -32767;
  s.values = bandOf(4, 4, [](int c, int r) { return c == 1 && r == 1 ? -32768 : 10 * (c + 1); });
  s.geotransform = utm(10, 10);
  const std::string f = scratch("two_sentinels.tif");
  writeRaster(f, s);
  const Terrain t = loadTerrain(f);
  EXPECT_GE(terrainStats(t).z_min, 10.0);
  EXPECT_TRUE(hasWarning(t, "value -32768, a nodata sentinel besides the declared -32767"));
}

TEST(RasterDem, DegreesThatLostTheirCrsAreRefused) {
  // an SRTM-like 1 arc-second ASCII grid without its .prj
  std::string text = "ncols 3\nnrows 3\nxllcorner 7\nyllcorner 45\ncellsize 0.000277777778\n";
  for (int r = 0; r < 3; ++r) text += "100 101 102\n";
  const std::string f = hapsim::test::writeScratch("srtm.asc", text);
  expectError(f, "degrees without their CRS?; expected a CRS (a .prj beside it");
  TerrainLoadOptions o;  // the way out the message names
  o.raster.size = Eigen::Vector2d(60, 60);
  EXPECT_DOUBLE_EQ(loadTerrain(f, o).grid->dx, 30.0);
}

TEST(RasterDem, MostlyOrAllNodataIsRefused) {
  RasterSpec s;
  s.width = 4;
  s.height = 4;
  s.nodata = 0;
  s.geotransform = utm(1, 1);
  s.values = bandOf(4, 4, [](int c, int) { return c == 0 ? 5.0 : 0.0; });
  const std::string f = scratch("mostly.tif");
  writeRaster(f, s);
  expectError(f, "12 of 16 (75%) cells are nodata (declared nodata 0); expected at most 50%");
  s.values = bandOf(4, 4, [](int, int) { return 0.0; });
  const std::string g = scratch("all.tif");
  writeRaster(g, s);
  expectError(g, "all 16 cells are nodata");
}

// --- geographic rasters: degrees to a local metric frame, or refused ---------------------------

TEST(RasterGeographic, DegreesBecomeMetresOfTheEllipsoidAtTheCentreLatitude) {
  RasterSpec s;
  s.width = 11;
  s.height = 11;
  s.values = bandOf(11, 11, [](int c, int) { return 50.0 + c; });
  // 0.001 deg pixels, centred on 45 N, 7 E
  s.geotransform = std::array<double, 6>{7 - 0.0055, 0.001, 0, 45 + 0.0055, 0, -0.001};
  s.crs = "EPSG:4326";
  const std::string f = scratch("degrees.tif");
  writeRaster(f, s);
  const Terrain t = loadTerrain(f);
  ASSERT_TRUE(t.grid);
  // the length of a degree at 45 deg on WGS84 (published): 78,847 m east, 111,132 m north
  EXPECT_NEAR(t.grid->dx, 78.847, 0.002);
  EXPECT_NEAR(t.grid->dy, 111.132, 0.002);
  EXPECT_NEAR(t.grid->origin.x(), -5 * t.grid->dx, 1e-9);
  EXPECT_NE(t.raster->frame.find("geographic CRS 'WGS 84' -> local equirectangular"),
            std::string::npos)
      << t.raster->frame;
  EXPECT_TRUE(hasWarning(t, "converted to a local metric frame"));
}

TEST(RasterGeographic, TooTallForOneLocalFrameIsRefusedNamingTheCrs) {
  RasterSpec s;
  s.width = 4;
  s.height = 4;
  s.values = bandOf(4, 4, [](int, int) { return 1.0; });
  s.geotransform = std::array<double, 6>{10, 1, 0, 50, 0, -1};  // 46..50 N
  s.crs = "EPSG:4269";
  const std::string f = scratch("tall.tif");
  writeRaster(f, s);
  expectError(f, "geographic CRS 'NAD83' over latitudes 46.5..49.5 deg");
  expectError(f, "gdalwarp -t_srs");
  // the two rows about the centre latitude (48 N) are within 1%
  TerrainLoadOptions o;
  o.raster.region = Eigen::AlignedBox2d(Eigen::Vector2d(-1e5, -6e4), Eigen::Vector2d(1e5, 6e4));
  const Terrain t = loadTerrain(f, o);
  EXPECT_EQ(t.grid->ny, 2);
}

// --- pixels, crops, resampling ----------------------------------------------------------------

TEST(RasterGrid, NonSquarePixelsKeepTheirSpacingInPhysicsToo) {
  RasterSpec s;
  s.width = 5;
  s.height = 3;
  s.values = bandOf(5, 3, [](int c, int r) { return 0.1 * c + 1.0 * r; });
  s.geotransform = utm(0.5, 2.0);
  s.crs = "EPSG:32633";
  const std::string f = scratch("nonsquare.tif");
  writeRaster(f, s);
  const Terrain t = loadTerrain(f);
  ASSERT_TRUE(t.grid);
  EXPECT_DOUBLE_EQ(t.grid->dx, 0.5);
  EXPECT_DOUBLE_EQ(t.grid->dy, 2.0);
  // every pixel's value at its own position, through the triangles physics uses
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 5; ++c) {
      const Eigen::Vector2d p = pixelXY(c, r, 5, 3, 0.5, 2.0);
      EXPECT_NEAR(groundHeight(t, p.x(), p.y()), 0.1 * c + 1.0 * r, 1e-6) << c << ", " << r;
    }
  const TerrainCollision collision(t);
  EXPECT_TRUE(collision.isHeightfield());
}

TEST(RasterGrid, RegionCropsAKilometreDemToARobotSizedPatch) {
  // 1.2 km x 1.2 km at 1 m; z = f(x, y) of the centred frame
  const int n = 1200;
  const auto f = [](double x, double y) { return 300 + 0.01 * x + 0.02 * y + std::sin(x / 7.0); };
  RasterSpec s;
  s.width = n;
  s.height = n;
  s.values = bandOf(n, n, [&](int c, int r) {
    const Eigen::Vector2d p = pixelXY(c, r, n, n, 1, 1);
    return f(p.x(), p.y());
  });
  s.geotransform = utm(1, 1);
  s.crs = "EPSG:32633";
  const std::string file = scratch("km.tif");
  writeRaster(file, s);
  TerrainLoadOptions o;
  o.raster.region =
      Eigen::AlignedBox2d(Eigen::Vector2d(100.2, -250.5), Eigen::Vector2d(120.2, -231));
  const Terrain t = loadTerrain(file, o);
  ASSERT_TRUE(t.grid);
  const HeightGrid& g = *t.grid;
  EXPECT_EQ(g.nx, 20);  // samples at x = 100.5 .. 119.5
  EXPECT_EQ(g.ny, 20);
  EXPECT_DOUBLE_EQ(g.origin.x(), 100.5);
  EXPECT_DOUBLE_EQ(g.origin.y(), -250.5);
  for (int iy = 0; iy < g.ny; iy += 7)
    for (int ix = 0; ix < g.nx; ix += 5) {
      const double x = g.origin.x() + ix, y = g.origin.y() + iy;
      EXPECT_NEAR(g.at(ix, iy), f(x, y), 1e-4);
    }
  EXPECT_EQ(t.raster->window[2], 20);
  EXPECT_EQ(t.raster->window[3], 20);
  EXPECT_EQ(t.raster->width, n);

  TerrainLoadOptions outside;
  outside.raster.region = Eigen::AlignedBox2d(Eigen::Vector2d(550, 0), Eigen::Vector2d(650, 10));
  expectError(file, "region x 550..650, y 0..10 m reaches outside the raster (x -600..600",
              outside);
  TerrainLoadOptions thin;
  thin.raster.region = Eigen::AlignedBox2d(Eigen::Vector2d(0.6, 0), Eigen::Vector2d(0.9, 10));
  expectError(file, "holds 0 x 10 samples", thin);
}

TEST(RasterGrid, ResampleKeepsTheExtentAndInterpolatesLinearly) {
  RasterSpec s;
  s.width = 5;
  s.height = 5;
  s.values = bandOf(5, 5, [](int c, int r) { return 2.0 * c + 1.0 * r; });
  s.geotransform = utm(1, 1);
  const std::string f = scratch("coarse.tif");
  writeRaster(f, s);
  TerrainLoadOptions o;
  o.raster.resample = 0.25;
  const Terrain fine = loadTerrain(f, o);
  ASSERT_TRUE(fine.grid);
  EXPECT_EQ(fine.grid->nx, 17);
  EXPECT_DOUBLE_EQ(fine.grid->dx, 0.25);
  EXPECT_DOUBLE_EQ(fine.grid->origin.x(), -2.0);
  // a plane stays a plane: linear interpolation is exact on it
  for (int iy = 0; iy < 17; ++iy)
    for (int ix = 0; ix < 17; ++ix)
      EXPECT_NEAR(fine.grid->at(ix, iy), 2.0 * (ix * 0.25) + 1.0 * (4 - iy * 0.25), 1e-5);
  o.raster.resample = 2.0;
  const Terrain coarse = loadTerrain(f, o);
  EXPECT_EQ(coarse.grid->nx, 3);
  EXPECT_DOUBLE_EQ(coarse.grid->dx, 2.0);
  const TerrainStats st = terrainStats(coarse);
  EXPECT_DOUBLE_EQ(st.size().x(), 4.0);
}

TEST(RasterGrid, ScaleAndOffsetApplyLast) {
  RasterSpec s;
  s.width = 2;
  s.height = 2;
  s.values = {{1, 1, 1, 1}};
  s.geotransform = utm(1, 1);
  const std::string f = scratch("scaled.tif");
  writeRaster(f, s);
  TerrainLoadOptions o;
  o.scale = 2;
  o.offset = Eigen::Vector3d(10, 20, 30);
  const Terrain t = loadTerrain(f, o);
  EXPECT_DOUBLE_EQ(t.grid->origin.x(), 9.0);
  EXPECT_DOUBLE_EQ(t.grid->dx, 2.0);
  EXPECT_FLOAT_EQ(t.grid->at(0, 0), 32.0f);
  // the file has no CRS: said, not silent
  EXPECT_TRUE(hasWarning(t, "the file has no CRS; its pixel size is taken as metres"));
}

// --- bad files ---------------------------------------------------------------------------------

TEST(RasterBad, CorruptTruncatedAndWrongFilesAreOneLineErrors) {
  const std::string garbage = hapsim::test::writeScratch("garbage.tif", "this is not a tiff");
  expectError(garbage, "cannot read (");
  const std::string empty = hapsim::test::writeScratch("empty.asc", "");
  expectError(empty, "cannot read (");
  const std::string bad_asc =
      hapsim::test::writeScratch("bad.asc", "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\n");
  expectError(bad_asc, "cannot read (");

  // a valid header with most of the pixels cut off
  RasterSpec s;
  s.width = 64;
  s.height = 64;
  s.values = bandOf(64, 64, [](int c, int r) { return c * r; });
  s.geotransform = utm(1, 1);
  const std::string full = scratch("full.tif");
  writeRaster(full, s);
  const std::string bytes = hapsim::test::readBytes(full);
  const std::string cut = hapsim::test::writeScratch("cut.tif", bytes.substr(0, bytes.size() / 3));
  expectError(cut, "expected blocks that fit the file");  // caught before GDAL reads the strip

  expectError(scratch("missing.png"), "no such file");
  TerrainLoadOptions up;
  up.up_axis = UpAxis::kY;
  expectError(full, "up_axis applies to mesh files", up);
  TerrainLoadOptions bad_size;
  bad_size.raster.size = Eigen::Vector2d(-1, 2);
  expectError(full, "size -1 x 2 m; expected two finite lengths > 0", bad_size);
}

TEST(RasterBad, RasterOptionsOnAMeshAreRefused) {
  const std::string obj =
      hapsim::test::writeScratch("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  TerrainLoadOptions o;
  o.raster.resample = 0.1;
  expectError(obj, "apply to raster terrains", o);
  expectError(hapsim::test::writeScratch("terrain.xyz", "1"), ".glb .png .bmp .tif");
}

TEST(RasterBad, IsRasterPathGoesByExtension) {
  EXPECT_TRUE(isRasterPath("a/b.TIF"));
  EXPECT_TRUE(isRasterPath("dem_nodata.dem"));
  EXPECT_TRUE(isRasterPath("x.asc"));
  EXPECT_FALSE(isRasterPath("hills.ply"));
  EXPECT_FALSE(isRasterPath("tif"));
}

// --- the third-party examples (../shared/terrain), when present --------------------------------

namespace {

std::string shared(const std::string& rel) {
  return std::string(HAPSIM_SOURCE_DIR) + "/../shared/terrain/" + rel;
}

}  // namespace

TEST(RasterExamples, MarsYardMatchesItsGdalMetadata) {
  const std::string f = shared("erc-marsyard-2022/marsyard2022_terrain_hm.tif");
  if (!std::filesystem::exists(f)) GTEST_SKIP() << f << " is not here";
  const Terrain t = loadTerrain(f);
  const TerrainStats st = terrainStats(t);
  // gdalinfo: 257 x 257, pixel 0.194552529182879, corners +-25 m, values 0.014..4.821
  EXPECT_NEAR(st.size().x(), 256 * 0.194552529182879, 1e-4);
  EXPECT_NEAR(st.min_xy.x(), -25 + 0.194552529182879 / 2, 1e-4);
  EXPECT_NEAR(st.z_min, 0.014433361262348822, 1e-6);
  EXPECT_NEAR(st.z_max, 4.820803273566031, 1e-6);
  EXPECT_EQ(t.raster->nodata_cells, 0);
  // model.sdf's <size>50 50 ...>: the samples span 50 m
  TerrainLoadOptions o;
  o.raster.size = Eigen::Vector2d(50, 50);
  EXPECT_NEAR(terrainStats(loadTerrain(f, o)).size().x(), 50.0, 1e-4);
}

TEST(RasterExamples, GazeboNodataDemIsFilledWithinItsValidRange) {
  const std::string f = shared("gz-common-dems/dem_nodata.dem");
  if (!std::filesystem::exists(f)) GTEST_SKIP() << f << " is not here";
  const Terrain t = loadTerrain(f);
  const TerrainStats st = terrainStats(t);
  EXPECT_EQ(t.raster->nodata_cells, 96);
  EXPECT_DOUBLE_EQ(st.z_min, 682.0);  // gdalinfo -stats (nodata -32767 excluded)
  EXPECT_DOUBLE_EQ(st.z_max, 2932.0);
  EXPECT_NEAR(t.grid->dx, 150.923076923077, 1e-6);  // non-square pixels
  EXPECT_DOUBLE_EQ(t.grid->dy, 216.0);
}

TEST(RasterExamples, VertiBenchWorldWithItsYamlScale) {
  const std::string f = shared("verti-bench-worlds/Worlds/1.bmp");
  if (!std::filesystem::exists(f)) GTEST_SKIP() << f << " is not here";
  // config1_high.yaml: length 64.5, width 64.5, min_height 0, max_height 16; DN 5..106
  const Terrain t = loadTerrain(f, imageOptions(64.5, 64.5, 0.0, 16.0));
  const TerrainStats st = terrainStats(t);
  EXPECT_NEAR(st.size().x(), 64.5, 1e-4);
  EXPECT_NEAR(st.z_min, 16.0 * 5 / 255, 1e-5);
  EXPECT_NEAR(st.z_max, 16.0 * 106 / 255, 1e-5);
}

namespace {

// Replays the raster fuzzer's seed `name` (first byte: the extension) as `file` in the scratch
// folder: the InputError message it loads with, or "" when it loads.
std::string fuzzSeedError(const std::string& name, const std::string& file, std::string& path) {
  const std::string input =
      hapsim::test::readBytes(std::string(HAPSIM_SOURCE_DIR) + "/tests/fuzz/corpus/raster/" + name);
  EXPECT_GT(input.size(), 1u);
  path = hapsim::test::writeScratch(file, input.substr(1));
  TerrainLoadOptions opt;
  opt.raster.size = Eigen::Vector2d(20, 20);
  try {
    loadTerrain(path, opt);
  } catch (const hapsim::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// a TIFF of many pixel-interleaved bands whose one-row block is 4 GB without a strip size that
// says so: refused by the block's own size (found by the raster fuzzer in CI's 45 s)
TEST(RasterLimits, ABlockOfGigabytesIsRefusedBeforeReading) {
  std::string tif;
  const std::string err =
      fuzzSeedError("regress_tiff_interleaved_huge_block", "huge_block.tif", tif);
  EXPECT_NE(err.find("expected blocks of at most 256 MB or 64 times the file"), std::string::npos)
      << err;
}

// a 302-byte TIFF whose strip byte count says 4 GB: GDAL allocated the whole strip before failing
// (35 s, 4 GB); found by the raster fuzzer
TEST(RasterLimits, ATiffBlockLargerThanTheFileIsRefusedBeforeReading) {
  std::string tif;
  const std::string err = fuzzSeedError("regress_tiff_huge_strip", "huge_strip.tif", tif);
  EXPECT_EQ(err, tif +
                     ": TIFF block (0, 0) of 4161331220 bytes in a file of 302 "
                     "bytes; expected blocks that fit the file");
}
