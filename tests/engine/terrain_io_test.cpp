// Terrain loading: every format, axes and units, overrides, grid detection, every bad input.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/input_error.h"
#include "engine/isolated.h"
#include "engine/terrain_gen.h"
#include "engine/terrain_io.h"
#include "engine/terrain_stats.h"
#include "tests/engine/terrain_test_util.h"

using namespace hapsim::engine;
using hapsim::InputError;
using hapsim::test::scratchDir;
using hapsim::test::writeScratch;

namespace {

// a 3 x 3 sample grid (0.5 m spacing) as OBJ text, split along our diagonal, Z up
std::string gridObj() {
  std::string s = "# 3x3 grid\n";
  for (int iy = 0; iy < 3; ++iy)
    for (int ix = 0; ix < 3; ++ix)
      s += "v " + std::to_string(0.5 * ix) + " " + std::to_string(0.5 * iy) + " " +
           std::to_string(0.1 * (ix + iy)) + "\n";
  for (int iy = 0; iy < 2; ++iy)
    for (int ix = 0; ix < 2; ++ix) {
      const int a = iy * 3 + ix + 1, b = a + 1, c = a + 4, d = a + 3;
      s += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
      s += "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
    }
  return s;
}

// a 1 m square (two triangles) in the file's own axes, as COLLADA with the given asset header
std::string squareDae(const std::string& asset, const std::string& positions) {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>)" +
         asset +
         R"(</asset>
  <library_geometries><geometry id="g" name="ground"><mesh>
    <source id="p"><float_array id="pa" count="12">)" +
         positions + R"(</float_array>
      <technique_common><accessor source="#pa" count="4" stride="3"><param name="X" type="float"/>
      <param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common>
    </source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="2"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2 0 2 3</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n" name="ground">
    <instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
}

// one horizontal triangle per OBJ object `o NAME`, each at its own spot along x
std::string objects(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string x0 = std::to_string(2 * i), x1 = std::to_string(2 * i + 1);
    const std::string v = std::to_string(3 * i + 1);
    s += "o " + names[i] + "\nv " + x0 + " 0 0\nv " + x1 + " 0 0\nv " + x0 + " 1 0\nf " + v + " " +
         std::to_string(3 * i + 2) + " " + std::to_string(3 * i + 3) + "\n";
  }
  return s;
}

// a glTF file over one 1 m square mesh (Y up, at file y = 0); `nodes` and `scene` are JSON text
std::string squareGltf(const std::string& name, const std::string& nodes,
                       const std::string& scene) {
  const float pos[12] = {0, 0, 0, 1, 0, 0, 1, 0, -1, 0, 0, -1};
  const uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
  {
    std::ofstream bin(scratchDir() / "unit_square.bin", std::ios::binary);
    bin.write(reinterpret_cast<const char*>(pos), sizeof pos);
    bin.write(reinterpret_cast<const char*>(idx), sizeof idx);
  }
  return writeScratch(name, R"({
  "asset": {"version": "2.0"},
  "buffers": [{"uri": "unit_square.bin", "byteLength": 60}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                  {"buffer": 0, "byteOffset": 48, "byteLength": 12}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                 "min": [0, 0, -1], "max": [1, 0, 0]},
                {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
  "nodes": )" + nodes + R"(,
  "scenes": [{"nodes": )" + scene +
                                R"(}], "scene": 0
})");
}

std::vector<std::string> obstacleNames(const Terrain& t) {
  std::vector<std::string> names;
  for (const auto& o : t.obstacles) names.push_back(o.name);
  std::sort(names.begin(), names.end());
  return names;
}

Eigen::AlignedBox3f bounds(const TriangleMesh& m) {
  Eigen::AlignedBox3f b;
  for (const auto& v : m.vertices) b.extend(v);
  return b;
}

void expectNear(const Eigen::Vector3f& a, const Eigen::Vector3f& b, double tol = 1e-5) {
  EXPECT_LT((a - b).norm(), tol) << "got (" << a.transpose() << "), want (" << b.transpose() << ")";
}

// the load fails with one line that names the file and contains `phrase`
void expectLoadError(const std::string& path, const std::string& phrase,
                     const TerrainLoadOptions& opt = {}) {
  try {
    loadTerrain(path, opt);
    ADD_FAILURE() << "no error for " << path;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(phrase), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

}  // namespace

TEST(TerrainLoad, ObjByHandIsZUpAndAGrid) {
  const Terrain t = loadTerrain(writeScratch("grid.obj", gridObj()));
  EXPECT_EQ(t.ground.vertices.size(), 9u);
  EXPECT_EQ(t.ground.triangles.size(), 8u);
  const auto b = bounds(t.ground);
  expectNear(b.min(), {0, 0, 0});
  expectNear(b.max(), {1, 1, 0.4f});
  ASSERT_TRUE(t.grid.has_value());
  EXPECT_EQ(t.grid->nx, 3);
  EXPECT_EQ(t.grid->ny, 3);
  EXPECT_NEAR(t.grid->dx, 0.5, 1e-6);
  EXPECT_NEAR(t.grid->at(2, 1), 0.3, 1e-6);
  EXPECT_TRUE(t.obstacles.empty());
  EXPECT_EQ(t.dropped_degenerate, 0);
}

TEST(TerrainLoad, ObjQuadsAreTriangulated) {
  const Terrain t =
      loadTerrain(writeScratch("quad.obj", "v 0 0 0\nv 2 0 0\nv 2 3 0\nv 0 3 0\nf 1 2 3 4\n"));
  EXPECT_EQ(t.ground.triangles.size(), 2u);
  EXPECT_NEAR(terrainStats(t).area_m2, 6.0, 1e-6);
}

TEST(TerrainLoad, AsciiPlyByHand) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 1\n1 0 1\n1 1 2\n0 1 2\n3 0 1 2\n3 0 2 3\n";
  const Terrain t = loadTerrain(writeScratch("square.ply", ply));
  EXPECT_EQ(t.ground.triangles.size(), 2u);
  const auto b = bounds(t.ground);
  expectNear(b.min(), {0, 0, 1});
  expectNear(b.max(), {1, 1, 2});  // Z up: PLY's z is height
  EXPECT_NEAR(terrainStats(t).slope_max_deg, 45.0, 1e-4);
}

TEST(TerrainLoad, AsciiStlByHandJoinsVertices) {
  const std::string stl =
      "solid s\n"
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\n"
      "endfacet\n"
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\n"
      "endfacet\nendsolid s\n";
  const Terrain t = loadTerrain(writeScratch("square.stl", stl));
  EXPECT_EQ(t.ground.triangles.size(), 2u);
  EXPECT_EQ(t.ground.vertices.size(), 4u);  // per-face normals dropped, positions joined
  expectNear(bounds(t.ground).max(), {1, 1, 0});
}

TEST(TerrainLoad, ColladaHonoursUnitAndYUp) {
  // centimetres, Y up: file (100, 50, -100) is 1 m along x, 0.5 m up, 1 m along -z = +y in ours
  const std::string asset = R"(<unit name="centimeter" meter="0.01"/><up_axis>Y_UP</up_axis>)";
  const Terrain t = loadTerrain(
      writeScratch("cm_yup.dae", squareDae(asset, "0 0 0  100 0 0  100 50 -100  0 50 -100")));
  ASSERT_EQ(t.ground.triangles.size(), 2u);
  const auto b = bounds(t.ground);
  expectNear(b.min(), {0, 0, 0});
  expectNear(b.max(), {1, 1, 0.5f});
}

TEST(TerrainLoad, ColladaZUpAndUpAxisOverride) {
  const std::string asset = R"(<unit name="meter" meter="1"/><up_axis>Z_UP</up_axis>)";
  const std::string path =
      writeScratch("zup.dae", squareDae(asset, "0 0 0  2 0 0  2 1 0.5  0 1 0.5"));
  expectNear(bounds(loadTerrain(path).ground).max(), {2, 1, 0.5f});
  // told the raw coordinates are Y up: file y (1) becomes height, file z (0.5) becomes -y
  TerrainLoadOptions opt;
  opt.up_axis = UpAxis::kY;
  const auto b = bounds(loadTerrain(path, opt).ground);
  expectNear(b.min(), {0, -0.5f, 0});
  expectNear(b.max(), {2, 0, 1});
}

TEST(TerrainLoad, GltfByHandIsYUpWithNodeTransformsAndObstacles) {
  // one square (Y up, at y = 0) used by the ground node and by a translated "Rock" node
  const float pos[12] = {0, 0, 0, 1, 0, 0, 1, 0, -1, 0, 0, -1};
  const uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
  {
    std::ofstream bin(scratchDir() / "square.bin", std::ios::binary);
    bin.write(reinterpret_cast<const char*>(pos), sizeof pos);
    bin.write(reinterpret_cast<const char*>(idx), sizeof idx);
  }
  const std::string gltf = R"({
  "asset": {"version": "2.0"},
  "buffers": [{"uri": "square.bin", "byteLength": 60}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                  {"buffer": 0, "byteOffset": 48, "byteLength": 12}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                 "min": [0, 0, -1], "max": [1, 0, 0]},
                {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}],
  "meshes": [{"name": "square", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
  "nodes": [{"name": "ground", "mesh": 0, "translation": [0, 2, 0]},
            {"name": "Rock_big", "mesh": 0, "translation": [5, 3, -6]}],
  "scenes": [{"nodes": [0, 1]}], "scene": 0
})";
  const Terrain t = loadTerrain(writeScratch("scene.gltf", gltf));
  // ground: Y-up height 2 becomes z = 2; file -z becomes +y
  const auto b = bounds(t.ground);
  expectNear(b.min(), {0, 0, 2});
  expectNear(b.max(), {1, 1, 2});
  ASSERT_EQ(t.obstacles.size(), 1u);
  EXPECT_EQ(t.obstacles[0].name, "Rock_big");
  // its pose carries the node translation (5, 3, -6) Y up = (5, 6, 3) Z up; the mesh stays local
  EXPECT_LT((t.obstacles[0].pose.translation() - Eigen::Vector3d(5, 6, 3)).norm(), 1e-6);
  expectNear(bounds(t.obstacles[0].mesh).max(), {1, 1, 0});
}

TEST(TerrainLoad, WrittenFilesLoadBackInEveryFormat) {
  HeightGrid g;
  g.nx = 5;
  g.ny = 4;
  g.dx = 0.25;
  g.dy = 0.5;
  g.origin = {-1, 2};
  for (int i = 0; i < g.nx * g.ny; ++i) g.z.push_back(0.05f * static_cast<float>(i % 7));
  Terrain ground_only;
  ground_only.ground = gridMesh(g);
  Terrain with_rock = ground_only;
  Obstacle rock;
  rock.name = "rock_0";
  rock.mesh.vertices = {{0, 0, 0}, {0.4f, 0, 0}, {0, 0.4f, 0}, {0, 0, 0.3f}};
  rock.mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  rock.pose.translation() = Eigen::Vector3d(0.5, 3, 0.2);
  rock.pose.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  with_rock.obstacles.push_back(rock);

  for (const std::string ext : {".ply", ".stl", ".obj", ".dae", ".glb", ".gltf"}) {
    SCOPED_TRACE(ext);
    const bool named = ext != ".ply" && ext != ".stl";
    const std::string path = (scratchDir() / ("written" + ext)).string();
    writeTerrain(named ? with_rock : ground_only, path);
    const Terrain t = loadTerrain(path);
    ASSERT_TRUE(t.grid.has_value());
    EXPECT_EQ(t.grid->nx, g.nx);
    EXPECT_EQ(t.grid->ny, g.ny);
    EXPECT_NEAR(t.grid->dx, g.dx, 1e-6);
    EXPECT_NEAR(t.grid->dy, g.dy, 1e-6);
    EXPECT_NEAR(t.grid->origin.x(), -1, 1e-6);
    EXPECT_NEAR(t.grid->origin.y(), 2, 1e-6);
    for (size_t i = 0; i < g.z.size(); ++i) EXPECT_NEAR(t.grid->z[i], g.z[i], 1e-6);
    if (!named) continue;
    ASSERT_EQ(t.obstacles.size(), 1u);
    EXPECT_EQ(t.obstacles[0].name, "rock_0");
    // the same world-space corners (OBJ bakes the pose into the vertices, the rest keep it)
    Eigen::AlignedBox3d want, got;
    for (const auto& v : rock.mesh.vertices) want.extend(rock.pose * v.cast<double>());
    for (const auto& v : t.obstacles[0].mesh.vertices)
      got.extend(t.obstacles[0].pose * v.cast<double>());
    EXPECT_LT((want.min() - got.min()).norm(), 1e-5);
    EXPECT_LT((want.max() - got.max()).norm(), 1e-5);
  }
}

TEST(TerrainLoad, OverridesScaleUpAxisOffset) {
  const std::string path = writeScratch("grid_o.obj", gridObj());
  TerrainLoadOptions opt;
  opt.scale = 2.0;
  opt.offset = Eigen::Vector3d(10, -5, 1);
  auto b = bounds(loadTerrain(path, opt).ground);
  expectNear(b.min(), {10, -5, 1});
  expectNear(b.max(), {12, -3, 1.8f});

  opt = {};
  opt.up_axis = UpAxis::kY;  // OBJ's y becomes height, its z becomes -y
  b = bounds(loadTerrain(path, opt).ground);
  expectNear(b.min(), {0, -0.4f, 0});
  expectNear(b.max(), {1, 0, 1});
}

TEST(TerrainLoad, ObstacleNamingRule) {
  const std::string obj =
      "o ground\nv 0 0 0\nv 4 0 0\nv 4 4 0\nv 0 4 0\nf 1 2 3\nf 1 3 4\n"
      "o tree_1\nv 1 1 0\nv 1.2 1 0\nv 1.1 1.2 0\nv 1.1 1.1 3\nf 5 7 6\nf 5 6 8\nf 6 7 8\nf 7 5 8\n"
      "o OBSTACLE-box\nv 2 2 0\nv 2.2 2 0\nv 2.1 2.2 0\nv 2.1 2.1 1\nf 9 11 10\nf 9 10 12\n"
      "o rocky_not_a_prefix_issue\nv 3 3 0\nv 3.2 3 0\nv 3.1 3.2 0\nv 3.1 3.1 0.5\nf 13 15 14\n"
      "o street\nv 0 5 0\nv 4 5 0\nv 4 6 0\nf 17 18 19\n";
  const Terrain t = loadTerrain(writeScratch("named.obj", obj));
  ASSERT_EQ(t.obstacles.size(), 3u);         // tree_1, OBSTACLE-box, rocky… (prefix "rock")
  EXPECT_EQ(t.ground.triangles.size(), 3u);  // ground + street
}

// ---- roles: ground or obstacle by the names inside the file, never by the file's name

TEST(TerrainRoles, TheFileNameNeverDecidesARole) {
  // files named like obstacles, each holding one mesh with no obstacle name: all ground. What
  // assimp 5.2 names the root node (which never decides) is noted per file.
  const std::string square = "v 0 0 0\nv 4 0 0\nv 4 4 0\nv 0 4 0\nf 1 2 3\nf 1 3 4\n";
  const std::string facets =
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\n"
      "endfacet\n";
  std::string binary_stl(80, ' ');
  binary_stl.replace(0, 4, "rock");  // the header is not a name
  const uint32_t one = 1;
  const float facet[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 1, 0};
  binary_stl.append(reinterpret_cast<const char*>(&one), 4);
  binary_stl.append(reinterpret_cast<const char*>(facet), sizeof facet);
  binary_stl.append(2, '\0');
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n3 0 1 2\n";
  std::string dae_scene = squareDae("<up_axis>Z_UP</up_axis>", "0 0 0  1 0 0  1 1 0  0 1 0");
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{R"(<visual_scene id="s">)",
                                            R"(<visual_scene id="rocks" name="rocks">)"},
        {"#s\"", "#rocks\""},
        {R"(name="ground")", R"(name="patch")"}})
    dae_scene.replace(dae_scene.find(from), from.size(), to);
  const std::string paths[] = {
      writeScratch("rocks_big.obj", square),  // root "rocks_big.obj", mesh "defaultobject"
      writeScratch("obstacle_park.obj", "o patch\n" + square),  // root "obstacle_park.obj"
      writeScratch("rock_a.ply", ply),                          // root "", mesh ""
      writeScratch("rock_s.stl", "solid s\n" + facets + "endsolid s\n"),  // root "", mesh "s"
      writeScratch("rock_u.stl", "solid\n" + facets + "endsolid\n"),      // root "<STL_ASCII>"
      writeScratch("rock_b.stl", binary_stl),                             // root "<STL_BINARY>"
      squareGltf("rock_one.gltf", R"([{"mesh": 0}])", "[0]"),  // root "nodes[0]", "meshes[0]"
      squareGltf("tree_two.gltf", R"([{"mesh": 0}, {"mesh": 0, "translation": [2, 0, 0]}])",
                 "[0, 1]"),                   // root "ROOT"
      writeScratch("rock_c.dae", dae_scene),  // root "rocks" (the visual scene), mesh "patch"
  };
  for (const std::string& path : paths) {
    SCOPED_TRACE(path);
    const Terrain t = loadTerrain(path);
    EXPECT_EQ(obstacleNames(t), std::vector<std::string>{});
    EXPECT_FALSE(t.ground.triangles.empty());
  }
}

TEST(TerrainRoles, NamesInsideTheFileStillSplitWhateverItIsCalled) {
  for (const std::string g : {"o", "g"}) {  // objects and groups
    SCOPED_TRACE(g);
    const Terrain t = loadTerrain(writeScratch(
        "rocks_big_" + g + ".obj", g + " rock_1\nv 0 0 0\nv 4 0 0\nv 4 4 1\nf 1 2 3\n" + g +
                                       " ground\nv 0 0 0\nv 4 0 0\nv 4 4 0\nf 4 5 6\n"));
    EXPECT_EQ(obstacleNames(t), std::vector<std::string>{"rock_1"});
    EXPECT_EQ(t.ground.triangles.size(), 1u);
  }
  const std::string facets =
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\n"
      "endfacet\n";
  const Terrain stl = loadTerrain(writeScratch("ground.stl", "solid ground\n" + facets +
                                                                 "endsolid ground\nsolid Tree_2\n" +
                                                                 facets + "endsolid Tree_2\n"));
  EXPECT_EQ(obstacleNames(stl), std::vector<std::string>{"Tree_2"});
  const Terrain gltf = loadTerrain(squareGltf(
      "world.gltf", R"([{"name": "ground", "mesh": 0}, {"name": "rock_7", "mesh": 0}])", "[0, 1]"));
  EXPECT_EQ(obstacleNames(gltf), std::vector<std::string>{"rock_7"});
}

TEST(TerrainRoles, ObstacleAndGroundNamePatterns) {
  const std::string path =
      writeScratch("solar_world.obj", objects({"ground", "panel_row_1", "Panel_Row_2", "pipe_a",
                                               "pipe_bb", "rocky_ground", "tree_1"}));
  // the built-in rule alone: rocky_ground and tree_1
  EXPECT_EQ(obstacleNames(loadTerrain(path)), (std::vector<std::string>{"rocky_ground", "tree_1"}));
  TerrainLoadOptions opt;
  opt.obstacle_names = {"panel*", "pipe_?"};
  opt.ground_names = {"rocky*"};
  const Terrain t = loadTerrain(path, opt);
  // patterns match case-insensitively and whole names (pipe_bb is not pipe_?); ground_names
  // overrides the built-in rock* for rocky_ground; tree_1 keeps the built-in rule
  EXPECT_EQ(obstacleNames(t),
            (std::vector<std::string>{"Panel_Row_2", "panel_row_1", "pipe_a", "tree_1"}));
  EXPECT_EQ(t.ground.triangles.size(), 3u);  // ground, pipe_bb, rocky_ground
}

TEST(TerrainRoles, TheOutermostNameDecidesForItsSubtreeAndGroundWins) {
  // Panels (two meshes below it) is one obstacle; rock_field keeps rock_5 below it as ground
  const std::string nodes = R"([
    {"name": "Terrain", "mesh": 0},
    {"name": "Panels", "children": [2, 3]},
    {"name": "Cube.001", "mesh": 0, "translation": [3, 0, 0]},
    {"name": "Cube.002", "mesh": 0, "translation": [5, 0, 0]},
    {"name": "rock_field", "children": [5]},
    {"name": "rock_5", "mesh": 0, "translation": [0, 0, -3]}])";
  const std::string path = squareGltf("panels.gltf", nodes, "[0, 1, 4]");
  EXPECT_EQ(obstacleNames(loadTerrain(path)), std::vector<std::string>{"rock_field"});
  TerrainLoadOptions opt;
  opt.obstacle_names = {"panels"};
  opt.ground_names = {"rock_field"};
  Terrain t = loadTerrain(path, opt);
  ASSERT_EQ(obstacleNames(t), std::vector<std::string>{"Panels"});
  EXPECT_EQ(t.obstacles[0].mesh.triangles.size(), 4u);
  EXPECT_EQ(t.ground.triangles.size(), 4u);  // Terrain and rock_5
  // everything an obstacle but the ground: ground_names wins over obstacle_names = {"*"}
  opt.obstacle_names = {"*"};
  opt.ground_names = {"terrain"};
  t = loadTerrain(path, opt);
  EXPECT_EQ(obstacleNames(t), (std::vector<std::string>{"Panels", "rock_field"}));
  EXPECT_EQ(t.ground.triangles.size(), 2u);
}

TEST(GlobMatch, StarQuestionMarkCaseAndLiterals) {
  EXPECT_TRUE(globMatch("panel*", "panel"));
  EXPECT_TRUE(globMatch("panel*", "PANEL_row_1"));
  EXPECT_FALSE(globMatch("panel*", "solar_panel"));
  EXPECT_TRUE(globMatch("*panel*", "solar_panel_3"));
  EXPECT_TRUE(globMatch("pipe_?", "pipe_a"));
  EXPECT_FALSE(globMatch("pipe_?", "pipe_"));
  EXPECT_FALSE(globMatch("pipe_?", "pipe_ab"));
  EXPECT_TRUE(globMatch("a*b*c", "aXbYc"));
  EXPECT_TRUE(globMatch("a*b*c", "abc"));
  EXPECT_FALSE(globMatch("a*b*c", "acb"));
  EXPECT_TRUE(globMatch("a*b", "aXbYb"));  // the star takes the first b, then backtracks
  EXPECT_TRUE(globMatch("*", ""));
  EXPECT_TRUE(globMatch("**", "x"));
  EXPECT_FALSE(globMatch("*?", ""));
  EXPECT_TRUE(globMatch("", ""));
  EXPECT_FALSE(globMatch("", "a"));
  // regex and shell specials are plain characters
  EXPECT_TRUE(globMatch("pipe.(1)+[a]", "pipe.(1)+[a]"));
  EXPECT_FALSE(globMatch("pipe.(1)", "pipeX(1)"));
  EXPECT_FALSE(globMatch("[ab]", "a"));
  // no exponential backtracking: many stars against a long near-miss
  EXPECT_FALSE(globMatch("a*a*a*a*a*a*a*a*b", std::string(5000, 'a')));
  EXPECT_EQ(nameRole("", {}), MeshRole::kNone);  // an unnamed mesh says nothing
  EXPECT_EQ(nameRole("Tree_3", {}), MeshRole::kObstacle);
}

TEST(TerrainLoad, DegenerateTrianglesAreDroppedAndCounted) {
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\nf 1 1 3\n";  // collinear, repeated
  const Terrain t = loadTerrain(writeScratch("degenerate.obj", obj));
  EXPECT_EQ(t.ground.triangles.size(), 1u);
  EXPECT_EQ(t.dropped_degenerate, 2);
  EXPECT_EQ(terrainStats(t).dropped_degenerate, 2);
  EXPECT_EQ(t.ground.vertices.size(), 3u);  // the unused vertex is gone
  ASSERT_FALSE(t.warnings.empty());
  EXPECT_NE(t.warnings[0].find("dropped 2 degenerate"), std::string::npos);
}

TEST(TerrainLoad, DownwardFacingGroundIsTurnedUp) {
  const Terrain t = loadTerrain(writeScratch("down.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 3 2\n"));
  const auto& m = t.ground;
  const Eigen::Vector3f n =
      (m.vertices[m.triangles[0][1]] - m.vertices[m.triangles[0][0]])
          .cross(m.vertices[m.triangles[0][2]] - m.vertices[m.triangles[0][0]]);
  EXPECT_GT(n.z(), 0);
  EXPECT_EQ(t.warnings.size(), 1u);
}

// ---- bad input: one line each, naming the file

TEST(TerrainLoadErrors, MissingFile) {
  expectLoadError((scratchDir() / "nope.obj").string(), "no such file");
}

TEST(TerrainLoadErrors, UnsupportedExtension) {
  expectLoadError(writeScratch("terrain.xyz", "1 2 3\n"), "unsupported extension '.xyz'");
}

TEST(TerrainLoadErrors, CorruptFiles) {
  expectLoadError(writeScratch("corrupt.glb", std::string("glTF\x02\0\0\0garbage", 15)),
                  "cannot read");
  expectLoadError(writeScratch("corrupt.ply",
                               "ply\nformat binary_little_endian 1.0\n"
                               "element vertex 1000\nproperty float x\nend_header\n"
                               "\x01\x02"),
                  "expected counts that fit the file");  // truncated: refused before assimp
  expectLoadError(writeScratch("corrupt.dae", "<COLLADA><unclosed"), "cannot read");
}

TEST(TerrainLoadErrors, EmptyMesh) {
  expectLoadError(writeScratch("empty.obj", "# nothing\nv 0 0 0\nv 1 0 0\n"), "empty");
  expectLoadError(writeScratch("blank.stl", "solid s\nendsolid s\n"), "");
}

TEST(TerrainLoadErrors, NonFiniteVertices) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  expectLoadError(writeScratch("nan.ply", header + "0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n"),
                  "expected finite coordinates");
  expectLoadError(writeScratch("inf.ply", header + "0 0 0\n1 0 0\n0 inf 0\n3 0 1 2\n"),
                  "expected finite coordinates");
}

TEST(TerrainLoadErrors, OnlyDegenerateTriangles) {
  expectLoadError(writeScratch("flat_line.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"),
                  "all 1 triangles are degenerate");
}

TEST(TerrainLoadErrors, NotTerrainLike) {
  // 200 km wide: wrong units
  expectLoadError(writeScratch("huge.obj", "v 0 0 0\nv 200000 0 0\nv 0 200000 0\nf 1 2 3\n"),
                  "extent");
  // a vertical wall
  expectLoadError(
      writeScratch("wall.obj", "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nf 1 2 3\nf 1 3 4\n"),
      "steeper than 80");
  // only obstacles
  expectLoadError(writeScratch("trees_only.obj", "o tree\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
                  "no ground triangles");
}

TEST(TerrainLoadErrors, NamePatternsThatMatchNothingOrNameARaster) {
  const std::string path = writeScratch("typo_world.obj", objects({"ground", "panel_1"}));
  TerrainLoadOptions opt;
  opt.obstacle_names = {"pannel*"};
  expectLoadError(path,
                  "obstacle_names pattern 'pannel*' matches no node or mesh name in the file; "
                  "expected a pattern for one of its names: ground, panel_1",
                  opt);
  opt.obstacle_names = {};
  opt.ground_names = {"typo_world.obj"};  // the root node's name (the file's) is not matched
  expectLoadError(path, "ground_names pattern 'typo_world.obj' matches no", opt);
  opt.ground_names = {"*"};
  expectLoadError(writeScratch("dem.asc", "not read\n"), "expected none for a raster terrain", opt);
  // everything an obstacle leaves no ground; the message says what else to use
  opt.ground_names = {};
  opt.obstacle_names = {"*"};
  expectLoadError(path, "or ground_names naming the ground's meshes", opt);
}

TEST(TerrainLoadErrors, BadOverrides) {
  const std::string path = writeScratch("grid_bad.obj", gridObj());
  TerrainLoadOptions opt;
  opt.scale = -1;
  expectLoadError(path, "scale -1", opt);
  opt.scale = 1;
  opt.offset.x() = std::nan("");
  expectLoadError(path, "offset", opt);
}

TEST(TerrainWrite, RefusesObstaclesInSingleMeshFormats) {
  TerrainGenOptions o;
  o.kind = "forest";
  const Terrain forest = generateTerrain(o);
  const std::string path = (scratchDir() / "forest.ply").string();
  EXPECT_THROW(writeTerrain(forest, path), InputError);
  EXPECT_THROW(writeTerrain(forest, (scratchDir() / "forest.xyz").string()), InputError);
}

// ---- grid detection

TEST(GridDetect, RoundTripsAndToleratesShuffling) {
  HeightGrid g;
  g.nx = 7;
  g.ny = 5;
  g.dx = 0.1;
  g.dy = 0.2;
  g.origin = {30.0, -12.5};
  for (int i = 0; i < g.nx * g.ny; ++i) g.z.push_back(std::sin(0.3f * static_cast<float>(i)));
  TriangleMesh m = gridMesh(g);
  // reverse vertex order and triangle order, rotate each triangle's indices
  const auto n = static_cast<uint32_t>(m.vertices.size());
  std::reverse(m.vertices.begin(), m.vertices.end());
  for (auto& t : m.triangles) t = {n - 1 - t[1], n - 1 - t[2], n - 1 - t[0]};
  std::reverse(m.triangles.begin(), m.triangles.end());
  const auto d = detectGrid(m);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->nx, g.nx);
  EXPECT_EQ(d->ny, g.ny);
  EXPECT_NEAR(d->dx, g.dx, 1e-6);
  EXPECT_NEAR(d->dy, g.dy, 1e-6);
  for (size_t i = 0; i < g.z.size(); ++i) EXPECT_EQ(d->z[i], g.z[i]);
}

TEST(GridDetect, RejectsWhatIsNotOurGrid) {
  HeightGrid g;
  g.nx = 4;
  g.ny = 4;
  g.dx = g.dy = 1.0;
  g.z.assign(16, 0.f);
  const TriangleMesh base = gridMesh(g);
  ASSERT_TRUE(detectGrid(base).has_value());

  TriangleMesh other_diagonal = base;  // quad (0,0) split along (1,0)-(0,1)
  other_diagonal.triangles[0] = {0, 1, 4};
  other_diagonal.triangles[1] = {1, 5, 4};
  EXPECT_FALSE(detectGrid(other_diagonal).has_value());

  TriangleMesh hole = base;
  hole.triangles.pop_back();
  EXPECT_FALSE(detectGrid(hole).has_value());

  TriangleMesh uneven = base;  // one column moved off the lattice
  for (auto& v : uneven.vertices)
    if (v.x() == 2.f) v.x() = 2.3f;
  EXPECT_FALSE(detectGrid(uneven).has_value());

  TriangleMesh jitter = base;  // float-size jitter is still a grid
  jitter.vertices[5].x() += 1e-6f;
  EXPECT_TRUE(detectGrid(jitter).has_value());
}

namespace {

// a COLLADA file whose one triangle sits under `levels` nested <node>s; `inside` goes into the
// innermost node after its geometry
std::string deepDae(int levels, const std::string& inside = "") {
  std::string s = R"(<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<asset><up_axis>Z_UP</up_axis></asset>
<library_geometries><geometry id="g"><mesh><source id="p">
<float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
<technique_common><accessor source="#pa" count="3" stride="3"><param name="X" type="float"/>
<param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
<vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
<triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
</mesh></geometry></library_geometries>
<library_visual_scenes><visual_scene id="s">)";
  for (int i = 0; i < levels; ++i) s += "<node id=\"n" + std::to_string(i) + "\">";
  s += "<instance_geometry url=\"#g\"/>" + inside;
  for (int i = 0; i < levels; ++i) s += "</node>";
  return s +
         "</visual_scene></library_visual_scenes>"
         "<scene><instance_visual_scene url=\"#s\"/></scene></COLLADA>\n";
}

// a glTF file with one triangle; node i has `children(i)` (node count `nodes`, the last holds
// the mesh); `nodes_json` replaces the node list when given
std::string gltfWithNodes(int nodes, const std::function<std::string(int)>& children) {
  std::string list;
  for (int i = 0; i < nodes; ++i)
    list += std::string(i ? "," : "") +
            (i + 1 == nodes ? "{\"mesh\":0}" : "{\"children\":[" + children(i) + "]}");
  // the triangle (0,0,0) (1,0,0) (0,0,-1) in Y-up coordinates, as base64 little-endian floats
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[)" + list +
         R"(],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,-1],"max":[1,0,0]}],
"bufferViews":[{"buffer":0,"byteLength":36}],
"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAAAAAAIC/"}]})";
}

std::string loadError(const std::string& path) {
  try {
    loadTerrain(path);
  } catch (const hapsim::InputError& e) {
    return e.what();
  }
  return "(loaded)";
}

}  // namespace

// assimp's readers recurse once per node level (COLLADA overflowed an 8 MB stack at ~6,600
// levels, glTF at ~35,000), and so does the scene walk: deep files are refused before assimp
TEST(TerrainLoadLimits, DeepSceneGraphsAreRefusedBeforeAssimpReadsThem) {
  EXPECT_EQ(loadError(writeScratch("deep_ok.dae", deepDae(50))), "(loaded)");
  const std::string dae = writeScratch("deep.dae", deepDae(100000));
  EXPECT_EQ(loadError(dae), dae + ": COLLADA scene graph 100000 nodes deep; expected at most 1000");
  const std::string gltf =
      writeScratch("deep.gltf", gltfWithNodes(100000, [](int i) { return std::to_string(i + 1); }));
  EXPECT_EQ(loadError(gltf), gltf + ": glTF scene graph 100000 nodes deep; expected at most 1000");
  // nesting of the markup itself (the JSON reader recurses on it)
  const std::string nested = writeScratch(
      "nested.gltf", "{\"asset\":{\"version\":\"2.0\"},\"extras\":" + std::string(100000, '[') +
                         std::string(100000, ']') + "}");
  EXPECT_NE(loadError(nested).find("glTF JSON arrays and objects nested 1025 deep; expected at "
                                   "most 1024 levels"),
            std::string::npos)
      << loadError(nested);
}

// a node that instances itself recursed forever in assimp; one instanced twice at every level
// expands to 2^levels nodes
TEST(TerrainLoadLimits, SelfInstancingAndExponentialExpansionAreRefused) {
  const std::string self = writeScratch("self.dae", deepDae(3, "<instance_node url=\"#n1\"/>"));
  EXPECT_EQ(loadError(self), self +
                                 ": COLLADA node 'n1' contains itself (through its children or "
                                 "instances); expected a scene graph without cycles");
  const std::string twice = writeScratch(
      "twice.gltf",
      gltfWithNodes(31, [](int i) { return std::to_string(i + 1) + "," + std::to_string(i + 1); }));
  EXPECT_EQ(loadError(twice), twice +
                                  ": glTF scene graph of more than 1000000 nodes once instances "
                                  "are expanded; expected at most 1000000");
}

// a PLY face with no indices passed assimp's validation (the reader leaves the mesh's primitive
// types unset) and aborted the process on an assert in its triangulation (found by the fuzzer)
TEST(TerrainLoadLimits, AFaceWithoutIndicesIsAnErrorNotAnAbort) {
  const std::string ply = writeScratch("empty_face.ply",
                                       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                       "property float y\nproperty float z\nelement face 2\n"
                                       "property list uchar int vertex_indices\nend_header\n"
                                       "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n0\n");
  EXPECT_EQ(loadError(ply),
            ply + ": mesh '' face 1 has no vertex indices; expected a point, line or polygon");
  // and a PLY header without its end line made assimp's reader loop forever
  const std::string cut = writeScratch("cut.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  EXPECT_EQ(loadError(cut),
            cut + ": PLY header has no end_header line; expected a complete header");
}

// a binary glTF whose JSON chunk claims 1.7 GB: assimp allocated and cleared all of it before
// failing (17 s, 1.7 GB; found by the fuzzer)
TEST(TerrainLoadLimits, AGlbChunkLongerThanItsFileIsRefusedFirst) {
  std::string glb = "glTF";
  for (uint32_t v : {2u, 64u, 0x66000000u, 0x4E4F534Au})
    for (int k = 0; k < 4; ++k) glb += static_cast<char>((v >> (8 * k)) & 0xFF);
  glb += "{\"asset\":{\"version\":\"2.0\"}}";
  const std::string path = writeScratch("huge_chunk.glb", glb);
  EXPECT_EQ(loadError(path), path +
                                 ": binary glTF JSON chunk of 1711276032 bytes in a file of 47 "
                                 "bytes; expected a chunk that fits the file");
}

// a PLY header claiming 10^12 vertices: assimp reserved the claim before reading (a claim of 10^99
// took 89 s and 11 GB; found by the fuzzer)
TEST(TerrainLoadLimits, PlyElementCountsMustFitTheFile) {
  const std::string ply = writeScratch(
      "huge_count.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n" +
          std::string(24, '\0'));
  EXPECT_EQ(loadError(ply), ply +
                                ": PLY header declares 1000000000000 'vertex' elements (at least "
                                "1.2e+13 bytes of data) but the file has 24 bytes after its "
                                "header; expected counts that fit the file");
}

// a face whose list claims 5 x 10^8 indices in a 150-byte file: assimp reserved them and then read
// each one past the end of the file (50 s and 2 GB; the fuzzer's timeout in CI)
TEST(TerrainLoadLimits, PlyListCountsMustFitTheFile) {
  const std::string header =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uint int vertex_indices\nend_header\n";
  const std::string ascii =
      writeScratch("huge_list.ply",
                   "ply\nformat ascii 1.0\n" + header + "0 0 0\n1 0 0\n0 1 0\n500000000 0 1 2\n");
  EXPECT_EQ(loadError(ascii), ascii +
                                  ": PLY 'face' element 0 has a list of 500000000 values where "
                                  "at most 3 fit; expected a list count that fits the file");
  std::string body(36, '\0');  // three vertices at the origin
  for (uint32_t v : {500000000u, 0u, 1u, 2u})
    for (int k = 0; k < 4; ++k) body += static_cast<char>((v >> (8 * k)) & 0xFF);
  const std::string binary =
      writeScratch("huge_list_b.ply", "ply\nformat binary_little_endian 1.0\n" + header + body);
  EXPECT_EQ(loadError(binary), binary +
                                   ": PLY 'face' element 0 has a list of 500000000 values where "
                                   "at most 3 fit; expected a list count that fits the file");
  // a list that fits still loads, in both encodings
  const std::string fine = writeScratch(
      "fine_list.ply", "ply\nformat ascii 1.0\n" + header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_NO_THROW(hapsim::engine::loadTerrain(fine));
}

// assimp reads a mesh in a child process with CPU and memory limits (engine/isolated.h): a file
// that makes it allocate without end is an error, not the machine's memory. This one (found by
// the mesh fuzzer) has a control character in a COLLADA index list; assimp took 14 GB and 86 s.
TEST(TerrainLoadLimits, AReaderThatAllocatesWithoutEndStopsAtItsMemoryLimit) {
  if (!kMemoryLimitHolds)
    GTEST_SKIP() << "AddressSanitizer maps terabytes up front: the address space is not limited";
  HeightGrid g;
  g.nx = g.ny = 4;
  g.dx = g.dy = 1;
  g.z.assign(16, 0.0f);
  Terrain flat;
  flat.ground = gridMesh(g);
  const std::string good = (scratchDir() / "to_break.dae").string();
  writeTerrain(flat, good);
  std::string text = hapsim::test::readBytes(good);
  const size_t p = text.find("<p>");
  ASSERT_NE(p, std::string::npos);
  const size_t tenth = text.find(' ', text.find(' ', p + 20) + 1);  // a few indices in
  text.insert(tenth, "\x1c");
  const std::string bad = writeScratch("control_char.dae", text);
  setenv("HAPSIM_MESH_MEMORY_MB", "256", 1);
  const std::string error = loadError(bad);
  unsetenv("HAPSIM_MESH_MEMORY_MB");
  EXPECT_EQ(error, bad +
                       ": cannot read: the mesh reader needed more than its limit of 256 MB; "
                       "expected a valid dae file (HAPSIM_MESH_CPU_S and HAPSIM_MESH_MEMORY_MB "
                       "raise the limits)");
  EXPECT_NO_THROW(loadTerrain(good));
}

// a PLY file the header checks let through, whose reader then asked for the next value of a list
// 10^9 times at the end of the file: the file system assimp reads through stops it
TEST(TerrainLoadLimits, AReaderThatReadsOnPastTheEndOfItsFileIsStopped) {
  const std::string corpus = hapsim::test::readBytes(
      std::string(HAPSIM_SOURCE_DIR) + "/tests/fuzz/corpus/mesh/regress_ply_reads_past_the_end");
  ASSERT_FALSE(corpus.empty());
  const std::string ply = writeScratch("past_the_end.ply", corpus.substr(1));
  EXPECT_EQ(loadError(ply), ply +
                                ": cannot read: the reader asked for data past the end of the "
                                "file 65 times; expected counts and sizes that fit the file");
}

TEST(TerrainLoadLimits, TheReadersLimitsComeFromTheEnvironmentAndAreChecked) {
  const std::string ply =
      writeScratch("limits.ply",
                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                   "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                   "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  setenv("HAPSIM_MESH_CPU_S", "-1", 1);
  EXPECT_EQ(loadError(ply), "HAPSIM_MESH_CPU_S='-1'; expected a number > 0");
  setenv("HAPSIM_MESH_CPU_S", "30", 1);
  EXPECT_EQ(loadError(ply), "(loaded)");
  unsetenv("HAPSIM_MESH_CPU_S");
}
