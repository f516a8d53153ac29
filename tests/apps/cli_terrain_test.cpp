// `hapsim terrain info|gen`: the real binary, its exit codes, its one-line errors, its JSON.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "tests/apps/cli_runner.h"

using hapsim::test::runHapsim;
using hapsim::test::scratch;
using hapsim::test::sourceDir;

namespace {

std::string bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST(CliTerrain, InfoJsonOnTheHillsAsset) {
  const auto r = runHapsim("terrain info '" + sourceDir() + "/assets/terrain/hills.ply' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["size_xy"][0].get<double>(), 32.32, 1e-4);
  EXPECT_NEAR(j["size_xy"][1].get<double>(), 32.47, 1e-4);
  EXPECT_NEAR(j["z_min"].get<double>(), 0.549, 1e-6);
  EXPECT_NEAR(j["z_max"].get<double>(), 2.973, 1e-6);
  EXPECT_TRUE(j["grid"].get<bool>());
  EXPECT_GT(j["slope_p95_deg"].get<double>(), j["slope_median_deg"].get<double>());
}

TEST(CliTerrain, InfoOverridesApply) {
  const std::string obj = scratch("tri.obj");
  std::ofstream(obj) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const auto r = runHapsim("terrain info '" + obj + "' --json --scale 3 --offset 1,2,5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["max_xy"][0].get<double>(), 4.0, 1e-6);
  EXPECT_NEAR(j["z_min"].get<double>(), 5.0, 1e-6);
}

TEST(CliTerrain, InfoNamePatternsSplitAWorld) {
  const std::string obj = scratch("rocks_world.obj");  // named like an obstacle: no matter
  std::ofstream(obj) << "o ground\nv 0 0 0\nv 9 0 0\nv 0 9 0\nf 1 2 3\n"
                        "o panel_1\nv 1 1 0.5\nv 2 1 0.5\nv 1 2 0.6\nf 4 5 6\n"
                        "o pipe_a\nv 3 3 0.2\nv 4 3 0.2\nv 3 4 0.3\nf 7 8 9\n"
                        "o rocky_ground\nv 5 5 0\nv 6 5 0\nv 5 6 0\nf 10 11 12\n";
  const auto plain = runHapsim("terrain info '" + obj + "' --json");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(nlohmann::json::parse(plain.out)["obstacles"].get<int>(), 1);  // rocky_ground
  const auto r = runHapsim("terrain info '" + obj +
                           "' --json --obstacle-names 'panel*,pipe_?' --ground-names 'rocky*'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["obstacles"].get<int>(), 2);
  EXPECT_EQ(j["triangles"].get<int>(), 2);
  const auto typo = runHapsim("terrain info '" + obj + "' --obstacle-names 'pannel*'");
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_EQ(lines(typo.err), 1) << typo.err;
  EXPECT_NE(typo.err.find("obstacle_names pattern 'pannel*' matches no node or mesh name"),
            std::string::npos)
      << typo.err;
}

TEST(CliTerrain, BadFilesExitTwoWithOneLine) {
  const std::string garbage = scratch("garbage.glb");
  std::ofstream(garbage) << "definitely not a glb";
  const std::string wall = scratch("wall.obj");
  std::ofstream(wall) << "v 0 0 0\nv 1 0 0\nv 1 0 1\nf 1 2 3\n";
  for (const std::string& file : {scratch("missing.ply"), scratch("terrain.txt"), garbage, wall}) {
    SCOPED_TRACE(file);
    if (file.ends_with(".txt")) std::ofstream(file) << "1 2 3\n";
    const auto r = runHapsim("terrain info '" + file + "'");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  const auto bad_axis = runHapsim("terrain info '" + wall + "' --up-axis x");
  EXPECT_EQ(bad_axis.exit_code, 2);
  EXPECT_NE(bad_axis.err.find("--up-axis 'x'"), std::string::npos) << bad_axis.err;
  const auto bad_offset = runHapsim("terrain info '" + wall + "' --offset 1,2");
  EXPECT_EQ(bad_offset.exit_code, 2);
  EXPECT_EQ(lines(bad_offset.err), 1) << bad_offset.err;
}

TEST(CliTerrain, GenReproducesTheCommittedAssets) {
  for (const std::string name : {"hills.ply", "forest.glb"}) {
    SCOPED_TRACE(name);
    const std::string kind = name.substr(0, name.find('.'));
    const std::string out = scratch(name);
    const auto r = runHapsim("terrain gen " + kind + " --out '" + out + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(bytes(out), bytes(sourceDir() + "/assets/terrain/" + name));
  }
}

TEST(CliTerrain, GenKindsAndBadOptions) {
  const auto ramp = runHapsim("terrain gen ramp --angle 15 --length 4 --width 2 --json --out '" +
                              scratch("ramp.ply") + "'");
  ASSERT_EQ(ramp.exit_code, 0) << ramp.err;
  EXPECT_NEAR(nlohmann::json::parse(ramp.out)["slope_max_deg"].get<double>(), 15.0, 1e-3);
  const auto kind = runHapsim("terrain gen volcano --out '" + scratch("v.ply") + "'");
  EXPECT_EQ(kind.exit_code, 2);
  EXPECT_EQ(lines(kind.err), 1) << kind.err;
  const auto angle =
      runHapsim("terrain gen tilt_table --angle 90 --out '" + scratch("t.ply") + "'");
  EXPECT_EQ(angle.exit_code, 2);
  EXPECT_NE(angle.err.find("angle_deg = 90"), std::string::npos) << angle.err;
  // obstacles do not fit a PLY
  const auto ply = runHapsim("terrain gen forest --out '" + scratch("forest.ply") + "'");
  EXPECT_EQ(ply.exit_code, 2);
  EXPECT_NE(ply.err.find("obstacles"), std::string::npos) << ply.err;
}

TEST(CliTerrain, GenHazardKindsAndInfoReadsThemBack) {
  struct Case {
    std::string args;
    double z_min, z_max;
  };
  const std::vector<Case> cases = {
      {"pits --ramp-deg 30 --count 2 --pit-size 6 --depth 1.5", -1.5, 0.0},
      {"terrace --steps 3 --step-height 0.4 --ramp-width 3", 0.0, 1.2},
      {"knife_ridge --angle 45 --height 2 --pass-width 4", 0.0, 2.0},
      {"boulders --count 10 --size 20 --height-min 0.5 --height-max 0.5", 0.0, 0.5},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const std::string out = scratch(c.args.substr(0, c.args.find(' ')) + ".ply");
    const auto gen = runHapsim("terrain gen " + c.args + " --json --out '" + out + "'");
    ASSERT_EQ(gen.exit_code, 0) << gen.err;
    const auto info = runHapsim("terrain info '" + out + "' --json");
    ASSERT_EQ(info.exit_code, 0) << info.err;
    const auto j = nlohmann::json::parse(info.out);
    EXPECT_TRUE(j["grid"].get<bool>());
    EXPECT_NEAR(j["z_min"].get<double>(), c.z_min, 1e-5);
    EXPECT_NEAR(j["z_max"].get<double>(), c.z_max, 0.006);  // boulders: the peak between samples
    EXPECT_EQ(j["size_xy"], nlohmann::json::parse(gen.out)["size_xy"]);
  }
  const auto pass =
      runHapsim("terrain gen knife_ridge --pass-width 40 --out '" + scratch("ridge.ply") + "'");
  EXPECT_EQ(pass.exit_code, 2);
  EXPECT_EQ(lines(pass.err), 1) << pass.err;
  EXPECT_NE(pass.err.find("pass_width = 40; expected"), std::string::npos) << pass.err;
}

// a scene graph 100,000 nodes deep crashed assimp's COLLADA reader (stack overflow); now it is
// one line and exit 2
TEST(CliTerrain, InfoOnADeepSceneGraphIsOneLineAndExitTwo) {
  const std::string dae = scratch("deep.dae");
  {
    std::ofstream out(dae);
    out << "<?xml version=\"1.0\"?>\n<COLLADA "
           "xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">"
           "<library_visual_scenes><visual_scene id=\"s\">";
    for (int i = 0; i < 100000; ++i) out << "<node>";
    for (int i = 0; i < 100000; ++i) out << "</node>";
    out << "</visual_scene></library_visual_scenes></COLLADA>\n";
  }
  const auto r = runHapsim("terrain info '" + dae + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, dae + ": COLLADA scene graph 100000 nodes deep; expected at most 1000\n");
}
