// Procedural terrains: the paper's scenario numbers, determinism down to file bytes, the committed
// assets, the simple kinds' geometry, and the hazard kinds' features where docs/terrain.md puts
// them.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/hash.h"
#include "core/input_error.h"
#include "core/units.h"
#include "engine/terrain_gen.h"
#include "engine/terrain_io.h"
#include "engine/terrain_shape.h"
#include "engine/terrain_stats.h"
#include "tests/engine/terrain_test_util.h"

using namespace hapsim::engine;
using hapsim::degToRad;
using hapsim::radToDeg;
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
  EXPECT_NEAR(s.z_max - s.z_min, 6 * std::tan(degToRad(25)), 1e-4);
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

// --- hazard kinds: pits, terrace, knife_ridge, boulders --------------------------------------

namespace {

TerrainGenOptions kindOpts(const std::string& kind) {
  TerrainGenOptions o;
  o.kind = kind;
  return o;
}

// the sample nearest (x, y)
double at(const HeightGrid& g, double x, double y) {
  const long ix = std::lround((x - g.origin.x()) / g.dx),
             iy = std::lround((y - g.origin.y()) / g.dy);
  EXPECT_TRUE(ix >= 0 && ix < g.nx && iy >= 0 && iy < g.ny) << x << ", " << y;
  return g.z[static_cast<size_t>(iy) * g.nx + ix];
}

uint64_t gridHash(const HeightGrid& g) {
  hapsim::Fnv1a h;
  h.bytes(g.z.data(), g.z.size() * sizeof(float));
  return h.digest();
}

// the slope (deg) of ground triangle i
double triangleSlope(const Terrain& t, size_t i) {
  const auto& tri = t.ground.triangles[i];
  const Eigen::Vector3d a = t.ground.vertices[tri[0]].cast<double>();
  const Eigen::Vector3d n = (t.ground.vertices[tri[1]].cast<double>() - a)
                                .cross(t.ground.vertices[tri[2]].cast<double>() - a)
                                .normalized();
  return radToDeg(std::acos(std::abs(n.z())));
}

// connected groups (8-neighbours) of samples more than `above` over z = 0: the boulders on a
// flat top; each one's samples as indices
std::vector<std::vector<size_t>> bumps(const HeightGrid& g, float above) {
  std::vector<int> label(g.z.size(), -1);
  std::vector<std::vector<size_t>> groups;
  for (size_t s = 0; s < g.z.size(); ++s) {
    if (g.z[s] <= above || label[s] >= 0) continue;
    groups.emplace_back();
    std::vector<size_t> todo = {s};
    label[s] = static_cast<int>(groups.size()) - 1;
    while (!todo.empty()) {
      const size_t c = todo.back();
      todo.pop_back();
      groups.back().push_back(c);
      const int cx = static_cast<int>(c % g.nx), cy = static_cast<int>(c / g.nx);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = cx + dx, y = cy + dy;
          if (x < 0 || y < 0 || x >= g.nx || y >= g.ny) continue;
          const size_t n = static_cast<size_t>(y) * g.nx + x;
          if (g.z[n] > above && label[n] < 0) {
            label[n] = label[s];
            todo.push_back(n);
          }
        }
    }
  }
  return groups;
}

}  // namespace

TEST(TerrainGenHazards, EveryKindsDefaultsPassTheChecks) {
  for (const std::string& kind : terrainKinds()) {
    SCOPED_TRACE(kind);
    EXPECT_FALSE(checkTerrainGen(kindOpts(kind)).has_value());
  }
}

TEST(TerrainGenHazards, PitFloorIsDepthBelowTheTopBehindAOneSampleWall) {
  const Terrain t = generateTerrain(kindOpts("pits"));
  const HeightGrid& g = *t.grid;
  const TerrainStats s = terrainStats(t);
  EXPECT_NEAR(s.size().x(), 30.0, 1e-9);
  EXPECT_NEAR(s.size().y(), 30.0, 1e-9);
  EXPECT_NEAR(g.dx, 0.1, 1e-12);
  EXPECT_EQ(s.z_max, 0.0);
  EXPECT_EQ(s.z_min, -2.0);
  // every sample is on the top or the floor: no slope between them but the one-cell wall
  for (float z : g.z) EXPECT_TRUE(z == 0.0f || z == -2.0f) << z;
  // one central pit: the floor spans x, y in [-2.5, 2.5] (edges included), the top starts one
  // sample further out
  EXPECT_EQ(at(g, 0, 0), -2.0);
  EXPECT_EQ(at(g, 2.5, 0), -2.0);
  EXPECT_EQ(at(g, -2.5, 2.5), -2.0);
  EXPECT_EQ(at(g, 2.6, 0), 0.0);
  EXPECT_EQ(at(g, 0, -2.6), 0.0);
  long floor = 0;
  for (float z : g.z) floor += z < 0;
  EXPECT_EQ(floor, 51 * 51);
}

TEST(TerrainGenHazards, PitCentresAreEvenlySpaced) {
  TerrainGenOptions o = kindOpts("pits");
  o.count = 3;
  o.pit_size = 4;
  o.depth = 1.5;
  const Terrain t = generateTerrain(o);
  const HeightGrid& g = *t.grid;
  // centres at -size/2 + size/n (i + 0.5): -10, 0, 10
  for (double cx : {-10.0, 0.0, 10.0})
    for (double cy : {-10.0, 0.0, 10.0}) {
      EXPECT_EQ(at(g, cx, cy), -1.5) << cx << ", " << cy;
      EXPECT_EQ(at(g, cx + 2, cy - 2), -1.5) << cx << ", " << cy;
      EXPECT_EQ(at(g, cx + 2.1, cy), 0.0) << cx << ", " << cy;
    }
  EXPECT_EQ(at(g, -5, 0), 0.0);  // the rim between two pits
  EXPECT_EQ(at(g, -15, -15), 0.0);
  long floor = 0;
  for (float z : g.z) floor += z < 0;
  EXPECT_EQ(floor, 9 * 41 * 41);
}

TEST(TerrainGenHazards, PitRampRunsDownTheWestWallFromTheSouthRim) {
  TerrainGenOptions o = kindOpts("pits");
  o.ramp_deg = 30;
  const Terrain t = generateTerrain(o);
  const HeightGrid& g = *t.grid;
  const double tan30 = std::tan(degToRad(30));
  // the ramp: x in [-2.5, -0.5], from the rim at y = -2.5 down to the floor at
  // y = -2.5 + depth / tan(ramp_deg) = 0.964
  for (double x : {-2.5, -1.5, -0.5}) {
    SCOPED_TRACE(x);
    EXPECT_NEAR(at(g, x, -2.5), 0.0, 1e-6);
    EXPECT_NEAR(at(g, x, -1.5), -tan30, 1e-6);
    EXPECT_NEAR(at(g, x, 0.5), -3 * tan30, 1e-6);
    EXPECT_EQ(at(g, x, 1.0), -2.0);
  }
  EXPECT_EQ(at(g, -0.4, -1.5), -2.0);  // east of the ramp: the floor
  EXPECT_EQ(at(g, 1.5, -2.5), -2.0);
  // the triangles wholly on the ramp have its incline
  int on_ramp = 0;
  for (size_t i = 0; i < t.ground.triangles.size(); ++i) {
    bool inside = true;
    for (uint32_t v : t.ground.triangles[i]) {
      const Eigen::Vector3f p = t.ground.vertices[v];
      inside = inside && p.x() > -2.45 && p.x() < -0.55 && p.y() > -2.45 && p.y() < 0.9;
    }
    if (!inside) continue;
    ++on_ramp;
    EXPECT_NEAR(triangleSlope(t, i), 30.0, 1e-3);
  }
  EXPECT_GT(on_ramp, 500);
}

TEST(TerrainGenHazards, RollingPitsStayWithinTheAmplitudeAndFollowTheSeed) {
  TerrainGenOptions o = kindOpts("pits");
  o.amplitude = 1.5;
  o.count = 2;
  const HeightGrid a = *generateTerrain(o).grid;
  float top_lo = INFINITY, top_hi = -INFINITY;
  for (float z : a.z)
    if (z != -2.0f) top_lo = std::min(top_lo, z), top_hi = std::max(top_hi, z);
  EXPECT_GE(top_lo, 0.0f);
  EXPECT_LE(top_hi, 1.5f);
  EXPECT_GT(top_hi - top_lo, 0.75f);  // rolling, not flat
  EXPECT_EQ(at(a, -7.5, -7.5), -2.0);
  EXPECT_EQ(gridHash(a), gridHash(*generateTerrain(o).grid));
  o.seed = 2;
  EXPECT_NE(gridHash(a), gridHash(*generateTerrain(o).grid));
}

TEST(TerrainGenHazards, TerraceFlatsAndSteps) {
  const Terrain t = generateTerrain(kindOpts("terrace"));
  const HeightGrid& g = *t.grid;
  // 2 steps of 0.5 m: 5 flats of 6 m, at 0, 0.5, 1, 0.5, 0 m, steps at x = +-3 and +-9
  const double centre[] = {-12, -6, 0, 6, 12}, level[] = {0, 0.5, 1.0, 0.5, 0};
  for (int k = 0; k < 5; ++k)
    for (double dx : {-2.9, 0.0, 2.9})
      for (double y : {-14.0, 0.0, 14.9}) {
        EXPECT_EQ(at(g, centre[k] + dx, y), level[k]) << centre[k] + dx << ", " << y;
      }
  // each step is one sample wide: the sample on the step line is the upper flat's
  EXPECT_EQ(at(g, -9.0, 0), 0.5);
  EXPECT_EQ(at(g, -9.1, 0), 0.0);
  EXPECT_EQ(at(g, 3.0, 0), 1.0);
  EXPECT_EQ(at(g, 3.1, 0), 0.5);
  const TerrainStats s = terrainStats(t);
  EXPECT_EQ(s.z_min, 0.0);
  EXPECT_EQ(s.z_max, 1.0);
}

TEST(TerrainGenHazards, TerraceRampStripIsASmoothInclineThroughTheFlatsCentres) {
  TerrainGenOptions o = kindOpts("terrace");
  o.ramp_width = 4;
  const Terrain t = generateTerrain(o);
  const HeightGrid& g = *t.grid;
  // strip y >= 11: z = 0.5 * max(0, 2 - |x| / 6)
  EXPECT_NEAR(at(g, 0, 13), 1.0, 1e-6);
  EXPECT_NEAR(at(g, 3, 11), 0.75, 1e-6);
  EXPECT_NEAR(at(g, -6, 15), 0.5, 1e-6);
  EXPECT_NEAR(at(g, 12, 12), 0.0, 1e-6);
  EXPECT_EQ(at(g, 3, 10.9), 1.0);  // the steps again
  // the strip's slope: atan(step_height / flat width) = atan(0.5 / 6) = 4.76 deg
  const double ramp = radToDeg(std::atan(0.5 / 6));
  double steepest = 0;
  for (size_t i = 0; i < t.ground.triangles.size(); ++i) {
    bool in_strip = true;
    for (uint32_t v : t.ground.triangles[i]) in_strip = in_strip && t.ground.vertices[v].y() > 11;
    if (in_strip) steepest = std::max(steepest, triangleSlope(t, i));
  }
  EXPECT_NEAR(steepest, ramp, 1e-3);
}

TEST(TerrainGenHazards, KnifeRidgeFlanksCrestAndPass) {
  const Terrain t = generateTerrain(kindOpts("knife_ridge"));
  const HeightGrid& g = *t.grid;
  const double run = 3 / std::tan(degToRad(50));  // 2.517 m from crest to foot
  EXPECT_NEAR(at(g, 0, 0), 3.0, 1e-6);
  EXPECT_NEAR(at(g, 1.0, 7), 3 - std::tan(degToRad(50)), 1e-5);
  EXPECT_EQ(at(g, run + 0.1, 0), 0.0);
  EXPECT_EQ(at(g, -run - 0.1, -14), 0.0);
  const TerrainStats s = terrainStats(t);
  EXPECT_NEAR(s.slope_max_deg, 50.0, 1.0);
  EXPECT_NEAR(s.z_max, 3.0, 1e-6);

  TerrainGenOptions o = kindOpts("knife_ridge");
  o.angle_deg = 35;
  o.height = 2;
  o.crest_width = 1;
  o.pass_width = 4;
  const Terrain p = generateTerrain(o);
  const HeightGrid& pg = *p.grid;
  // the pass: ground level for |y| <= 2, full ridge from |y| = 2 + 2.5 * 2 / tan 35 = 9.14 on
  const double rise = 2.5 * 2 / std::tan(degToRad(35));
  EXPECT_EQ(at(pg, 0, 0), 0.0);
  EXPECT_EQ(at(pg, 0.3, 2.0), 0.0);
  EXPECT_EQ(at(pg, 0, -2.0), 0.0);
  EXPECT_GT(at(pg, 0, 2.0 + 0.5 * rise), 0.5);
  EXPECT_LT(at(pg, 0, 2.0 + 0.5 * rise), 1.5);
  EXPECT_NEAR(at(pg, 0.5, 2.0 + rise + 0.1), 2.0, 1e-6);  // the flat crest, |x| <= 0.5
  EXPECT_NEAR(at(pg, -0.5, -10), 2.0, 1e-6);
  // the pass's sides are no steeper than the flanks: 35 deg is the steepest anywhere (within the
  // grid's sampling of the curved rise)
  EXPECT_NEAR(terrainStats(p).slope_max_deg, 35.0, 0.5);
}

TEST(TerrainGenHazards, BouldersCountHeightsClearDiscsAndPockets) {
  const Terrain t = generateTerrain(kindOpts("boulders"));
  const HeightGrid& g = *t.grid;
  const auto groups = bumps(g, 0.0f);
  ASSERT_EQ(groups.size(), 60u);
  for (const auto& b : groups) {
    float peak = 0;
    for (size_t s : b) peak = std::max(peak, g.z[s]);
    // the grid may miss the very peak by a little (the bump is flat-topped)
    EXPECT_GE(peak, 0.99 * 0.2);
    EXPECT_LE(peak, 0.6 + 1e-6);
  }
  // the clear discs: 3 m about the centre and about (+-12, +-12)
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      const double x = g.origin.x() + ix * g.dx, y = g.origin.y() + iy * g.dy;
      for (const auto& [cx, cy] :
           {std::pair{0.0, 0.0}, {12.0, 12.0}, {-12.0, 12.0}, {12.0, -12.0}, {-12.0, -12.0}})
        if (std::hypot(x - cx, y - cy) <= 3.0) {
          EXPECT_EQ(g.z[static_cast<size_t>(iy) * g.nx + ix], 0.0f) << x << ", " << y;
        }
    }
  // pockets: some neighbours are closer than the vehicle is wide (0.70 m)
  auto xy = [&](size_t s) {
    return Eigen::Vector2d(g.origin.x() + (s % g.nx) * g.dx, g.origin.y() + (s / g.nx) * g.dy);
  };
  double narrowest = INFINITY;
  for (size_t a = 0; a < groups.size(); ++a)
    for (size_t b = a + 1; b < groups.size(); ++b) {
      if ((xy(groups[a][0]) - xy(groups[b][0])).norm() > 4) continue;
      for (size_t i : groups[a])
        for (size_t j : groups[b]) narrowest = std::min(narrowest, (xy(i) - xy(j)).norm());
    }
  EXPECT_LT(narrowest, 0.7);
  EXPECT_GE(narrowest, 0.2);
}

TEST(TerrainGenHazards, BouldersFollowTheSeed) {
  TerrainGenOptions o = kindOpts("boulders");
  o.amplitude = 0.5;
  const uint64_t a = gridHash(*generateTerrain(o).grid);
  EXPECT_EQ(a, gridHash(*generateTerrain(o).grid));
  o.seed = 2;
  EXPECT_NE(a, gridHash(*generateTerrain(o).grid));
  o.amplitude = 0;
  EXPECT_NE(gridHash(*generateTerrain(o).grid),
            gridHash(*generateTerrain(kindOpts("boulders")).grid));
}

TEST(TerrainGenHazards, TooManyBouldersIsAnErrorNamingCount) {
  TerrainGenOptions o = kindOpts("boulders");
  o.count = 5000;
  try {
    generateTerrain(o);
    ADD_FAILURE();
  } catch (const hapsim::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("count = 5000"), std::string::npos) << e.what();
  }
}

TEST(TerrainGenHazards, EveryOutOfRangeFieldIsAnErrorNamingIt) {
  struct Case {
    std::string kind, field;
    std::function<void(TerrainGenOptions&)> set;
  };
  const std::vector<Case> cases = {
      {"pits", "size = -1", [](auto& o) { o.size = -1; }},
      {"pits", "size = 3000", [](auto& o) { o.size = 3000; }},
      {"pits", "size = nan", [](auto& o) { o.size = NAN; }},
      {"pits", "amplitude = -1", [](auto& o) { o.amplitude = -1; }},
      {"pits", "amplitude = 30", [](auto& o) { o.amplitude = 30; }},
      {"pits", "count = 0", [](auto& o) { o.count = 0; }},
      {"pits", "pit_size = 0", [](auto& o) { o.pit_size = 0; }},
      {"pits", "pit_size = 15", [](auto& o) { o.count = 2, o.pit_size = 15; }},
      {"pits", "depth = 0", [](auto& o) { o.depth = 0; }},
      {"pits", "depth = 30", [](auto& o) { o.depth = 30; }},
      {"pits", "depth = inf", [](auto& o) { o.depth = INFINITY; }},
      {"pits", "ramp_deg = 95", [](auto& o) { o.ramp_deg = 95; }},
      {"pits", "ramp_deg = 10", [](auto& o) { o.ramp_deg = 10; }},
      {"pits", "pit_size = 2", [](auto& o) { o.pit_size = 2, o.ramp_deg = 80; }},
      {"pits", "resolution = 0.01", [](auto& o) { o.size = 2000, o.resolution = 0.01; }},
      {"terrace", "steps = 0", [](auto& o) { o.steps = 0; }},
      {"terrace", "steps = 100", [](auto& o) { o.steps = 100; }},
      {"terrace", "step_height = 0", [](auto& o) { o.step_height = 0; }},
      {"terrace", "step_height = 20", [](auto& o) { o.step_height = 20; }},
      {"terrace", "ramp_width = -1", [](auto& o) { o.ramp_width = -1; }},
      {"terrace", "ramp_width = 31", [](auto& o) { o.ramp_width = 31; }},
      {"knife_ridge", "angle_deg = 0", [](auto& o) { o.angle_deg = 0; }},
      {"knife_ridge", "angle_deg = 90", [](auto& o) { o.angle_deg = 90; }},
      {"knife_ridge", "height = 0", [](auto& o) { o.height = 0; }},
      {"knife_ridge", "height = 20", [](auto& o) { o.height = 20; }},
      {"knife_ridge", "crest_width = 30", [](auto& o) { o.crest_width = 30; }},
      {"knife_ridge", "pass_width = 30", [](auto& o) { o.pass_width = 30; }},
      {"knife_ridge", "pass_width = -2", [](auto& o) { o.pass_width = -2; }},
      {"boulders", "count = 0", [](auto& o) { o.count = 0; }},
      {"boulders", "count = 100001", [](auto& o) { o.count = 100001; }},
      {"boulders", "radius_min = 0", [](auto& o) { o.radius_min = 0; }},
      {"boulders", "radius_max = 0.1", [](auto& o) { o.radius_max = 0.1; }},
      {"boulders", "radius_max = 15", [](auto& o) { o.radius_max = 15; }},
      {"boulders", "height_min = 0", [](auto& o) { o.height_min = 0; }},
      {"boulders", "height_max = 0.1", [](auto& o) { o.height_max = 0.1; }},
      {"boulders", "height_max = 30", [](auto& o) { o.height_max = 30; }},
      // a field the kind does not use is still checked against its own limits
      {"flat", "depth = -1", [](auto& o) { o.depth = -1; }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.kind + ": " + c.field);
    TerrainGenOptions o = kindOpts(c.kind);
    c.set(o);
    const auto p = checkTerrainGen(o);
    ASSERT_TRUE(p.has_value());
    try {
      generateTerrain(o);
      ADD_FAILURE() << "no error";
    } catch (const hapsim::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(c.field + "; expected "), std::string::npos) << what;
    }
  }
}
