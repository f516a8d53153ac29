// Procedural terrains: the paper's scenario numbers, determinism down to file bytes, the committed
// assets, and the simple kinds' geometry.

#include <gtest/gtest.h>

#include <cmath>

#include "engine/input_error.h"
#include "engine/terrain_gen.h"
#include "engine/terrain_io.h"
#include "engine/terrain_shape.h"
#include "engine/terrain_stats.h"
#include "tests/engine/terrain_test_util.h"

using namespace hapsim::engine;
using hapsim::test::readBytes;
using hapsim::test::scratchDir;

namespace {

Terrain gen(const std::string& kind, uint64_t seed = kDefaultTerrainSeed) {
  TerrainGenOptions o;
  o.kind = kind;
  o.seed = seed;
  return generateTerrain(o);
}

std::string written(const Terrain& t, const std::string& name) {
  const std::string path = (scratchDir() / name).string();
  writeTerrain(t, path);
  return readBytes(path);
}

std::string asset(const std::string& name) {
  return std::string(HAPSIM_SOURCE_DIR) + "/assets/terrain/" + name;
}

}  // namespace

TEST(TerrainGen, HillsMatchesPaperScenario1) {
  const Terrain t = gen("hills");
  const TerrainStats s = terrainStats(t);
  EXPECT_NEAR(s.size().x(), 32.32, 1e-4);
  EXPECT_NEAR(s.size().y(), 32.47, 1e-4);
  EXPECT_NEAR(s.z_min, 0.549, 1e-6);
  EXPECT_NEAR(s.z_max, 2.973, 1e-6);
  EXPECT_TRUE(s.grid);
  EXPECT_NEAR(s.grid_dx, 0.1, 0.001);
  EXPECT_NEAR(s.grid_dy, 0.1, 0.001);
  // hilly: typical slopes around 10–15 deg, steep patches past 30 deg for the planner to avoid
  EXPECT_GT(s.slope_median_deg, 9.0);
  EXPECT_LT(s.slope_median_deg, 15.0);
  EXPECT_GT(s.slope_max_deg, 30.0);
  EXPECT_EQ(s.obstacles, 0);
}

TEST(TerrainGen, ForestMatchesPaperScenario2) {
  const Terrain t = gen("forest");
  const TerrainStats s = terrainStats(t);
  EXPECT_NEAR(s.size().x(), 43.76, 1e-4);
  EXPECT_NEAR(s.size().y(), 43.79, 1e-4);
  EXPECT_NEAR(s.z_min, 0.582, 1e-6);
  EXPECT_NEAR(s.z_max, 1.426, 1e-6);
  EXPECT_TRUE(s.grid);
  EXPECT_GE(s.obstacles, 36);
  EXPECT_LE(s.obstacles, 200);
  int trees = 0, rocks = 0;
  for (const auto& ob : t.obstacles) {
    Eigen::AlignedBox3d box;  // world frame
    for (const auto& v : ob.mesh.vertices) box.extend(ob.pose * v.cast<double>());
    const double ground = groundHeight(t, ob.pose.translation().x(), ob.pose.translation().y());
    const double top = box.max().z() - ground, radius = 0.5 * box.sizes().x();
    // every base is buried: no corner of the footprint floats above the ground
    EXPECT_LT(box.min().z(), ground);
    if (ob.name.rfind("tree", 0) == 0) {
      ++trees;
      EXPECT_GE(top, 3.0 - 1e-6);
      EXPECT_LE(top, 6.0 + 1e-6);
      EXPECT_GE(radius, 0.15 - 1e-3);
      EXPECT_LE(radius, 0.30 + 1e-3);
    } else {
      ASSERT_EQ(ob.name.rfind("rock", 0), 0u) << ob.name;
      ++rocks;
      EXPECT_LE(top, 0.45 + 1e-6);
    }
  }
  EXPECT_GT(trees, 30);
  EXPECT_GT(rocks, 10);
}

TEST(TerrainGen, SameSeedSameBytesOtherSeedOtherBytes) {
  for (const std::string kind : {"hills", "forest"}) {
    SCOPED_TRACE(kind);
    const std::string ext = kind == "hills" ? ".ply" : ".glb";
    const std::string a = written(gen(kind, 7), kind + "_a" + ext);
    const std::string b = written(gen(kind, 7), kind + "_b" + ext);
    const std::string c = written(gen(kind, 8), kind + "_c" + ext);
    EXPECT_GT(a.size(), 1000u);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
  }
}

TEST(TerrainGen, DefaultSeedReproducesCommittedAssets) {
  EXPECT_EQ(written(gen("hills"), "hills.ply"), readBytes(asset("hills.ply")))
      << "regenerate: hapsim terrain gen hills --out assets/terrain/hills.ply";
  EXPECT_EQ(written(gen("forest"), "forest.glb"), readBytes(asset("forest.glb")))
      << "regenerate: hapsim terrain gen forest --out assets/terrain/forest.glb";
}

TEST(TerrainGen, CommittedAssetsLoadAsHeightfields) {
  const Terrain hills = loadTerrain(asset("hills.ply"));
  ASSERT_TRUE(hills.grid.has_value());
  EXPECT_NEAR(terrainStats(hills).z_max, 2.973, 1e-6);
  const Terrain forest = loadTerrain(asset("forest.glb"));
  ASSERT_TRUE(forest.grid.has_value());
  EXPECT_EQ(forest.obstacles.size(), gen("forest").obstacles.size());
}

TEST(TerrainGen, RampTiltTableAndFlat) {
  TerrainGenOptions o;
  o.kind = "ramp";
  o.angle_deg = 25;
  o.length = 6;
  o.width = 3;
  TerrainStats s = terrainStats(generateTerrain(o));
  EXPECT_NEAR(s.slope_max_deg, 25.0, 1e-3);
  EXPECT_NEAR(s.z_max - s.z_min, 6 * std::tan(25 * M_PI / 180), 1e-4);
  EXPECT_NEAR(s.size().y(), 3.0, 1e-9);
  EXPECT_TRUE(s.grid);

  o.kind = "tilt_table";
  o.angle_deg = 20;
  o.size = 4;
  s = terrainStats(generateTerrain(o));
  EXPECT_NEAR(s.slope_median_deg, 20.0, 1e-3);  // every triangle is on the tilted plane
  EXPECT_NEAR(s.slope_max_deg, 20.0, 1e-3);
  EXPECT_NEAR(s.size().x(), 4.0, 1e-9);

  o.kind = "flat";
  s = terrainStats(generateTerrain(o));
  EXPECT_EQ(s.slope_max_deg, 0.0);
  EXPECT_EQ(s.z_min, 0.0);
  EXPECT_EQ(s.z_max, 0.0);
  EXPECT_NEAR(s.grid_dx, 0.1, 1e-12);
}

TEST(TerrainGen, BadOptionsNameTheField) {
  TerrainGenOptions o;
  o.kind = "mountains";
  EXPECT_THROW(generateTerrain(o), hapsim::InputError);
  o.kind = "ramp";
  o.angle_deg = 95;
  try {
    generateTerrain(o);
    ADD_FAILURE();
  } catch (const hapsim::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("angle_deg = 95"), std::string::npos) << e.what();
  }
  o.angle_deg = 10;
  o.resolution = 0.0;
  EXPECT_THROW(generateTerrain(o), hapsim::InputError);
}
