// The HTML report of a run folder and the comparison of several: sections, images, plots, tables,
// and one-line errors on bad run-folder content. Plots need the gnuplot program (setup.sh).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "render/image.h"
#include "render/output.h"
#include "render/report.h"
#include "render/run_folder.h"

namespace hapsim::render {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void write(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

// a small but complete run folder: `growth` sets how fast the planner's tree grows
std::string makeRun(const std::string& name, const std::string& mode, const std::string& outcome,
                    int seed, double growth, bool with_png = true) {
  const std::string dir = ::testing::TempDir() + "/report_test/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  write(dir + "/result.json",
        "{\"scenario\": \"ridge\", \"seed\": " + std::to_string(seed) + ", \"outcome\": \"" +
            outcome +
            "\", \"sim_time_s\": 20.0, \"path_length_m\": 15.5, \"params\": {\"mode\": \"" + mode +
            "\"}}\n");
  std::string traj = "t,x,y,z,roll,pitch,yaw,v,omega,ltr\n";
  for (int i = 0; i <= 200; ++i) {
    const double t = i * 0.1;
    traj += std::to_string(t) + "," + std::to_string(0.75 * t) + ",0," +
            std::to_string(1 + 0.2 * std::sin(t)) + "," + std::to_string(5 * std::sin(t)) + "," +
            std::to_string(3 * std::cos(t)) + ",0,0.75,0," + std::to_string(0.1 * std::sin(t)) +
            "\n";
  }
  write(dir + "/trajectory.csv", traj);
  std::string planner =
      "t,tree_nodes,tree_nodes_created,graph_vertices,graph_edges,hazards,planner_bytes,tick_ms\n";
  for (int i = 0; i <= 20; ++i)
    planner += std::to_string(i) + "," + std::to_string(static_cast<int>(growth * i)) +
               ",0,0,0,0," + std::to_string(static_cast<int>(100 * growth * i)) + ",1.5\n";
  write(dir + "/planner.csv", planner);
  write(dir + "/events.jsonl",
        "{\"t\": 1.0, \"event\": \"subgoal\", \"kind\": \"local\", \"x\": -14.697094917297363, "
        "\"y\": 10.641511917114258, \"value\": 22.831039437645217}\n");
  if (with_png) {
    Image img;
    img.width = 32;
    img.height = 24;
    img.rgb.assign(3 * 32 * 24, 128);
    writePng(dir + "/final.png", img);
  }
  return dir;
}

TEST(Report, HasItsSectionsAndItsImagesExist) {
  const std::string dir = makeRun("single", "hap", "reached", 1, 10);
  ReportLimits lim;
  lim.roll_limit_deg = lim.pitch_limit_deg = 60;
  lim.static_tip_deg = 45;
  const std::string path = writeRunReport(dir, lim);
  EXPECT_EQ(path, dir + "/report.html");
  const std::string html = slurp(path);
  for (const char* id :
       {"outcome", "metrics", "picture", "planner", "stability", "profile", "events"})
    EXPECT_NE(html.find("<section id=\"" + std::string(id) + "\">"), std::string::npos) << id;
  EXPECT_NE(html.find("reached"), std::string::npos);
  EXPECT_NE(html.find("path_length_m"), std::string::npos);
  EXPECT_NE(html.find("src=\"final.png\""), std::string::npos);
  EXPECT_NE(html.find("subgoal"), std::string::npos);
  // an event's details read as text, not as its JSON line
  EXPECT_NE(html.find("<td>at (-14.7, 10.64), kind local, value 22.83</td>"), std::string::npos);
  // every image the page names is beside it
  for (size_t at = html.find("src=\""); at != std::string::npos; at = html.find("src=\"", at + 1)) {
    const std::string file = html.substr(at + 5, html.find('"', at + 5) - at - 5);
    EXPECT_TRUE(fs::exists(dir + "/" + file)) << file;
  }
  if (gnuplotAvailable()) {
    for (const char* plot : {"planner", "stability", "profile"}) {
      const std::string svg = dir + "/plots/" + plot + ".svg";
      ASSERT_TRUE(fs::exists(svg)) << svg;
      EXPECT_NE(slurp(svg).find("<svg"), std::string::npos);
      EXPECT_NE(html.find("plots/" + std::string(plot) + ".svg"), std::string::npos);
    }
    // the tip limits are drawn and named
    EXPECT_NE(slurp(dir + "/plots/stability.svg").find("static tip angle"), std::string::npos);
  } else {
    EXPECT_NE(html.find("gnuplot"), std::string::npos)
        << "the report must say that plots are missing";
  }
}

TEST(Report, SaysWhatIsMissing) {
  const std::string dir = makeRun("bare", "hap", "tipped", 1, 10, false);
  fs::remove(dir + "/planner.csv");
  fs::remove(dir + "/events.jsonl");
  const std::string html =
      slurp(writeRunReport(dir, {}, "No picture: the run was made with --no-render."));
  EXPECT_NE(html.find("--no-render"), std::string::npos);
  EXPECT_NE(html.find("No planner.csv"), std::string::npos);
  EXPECT_NE(html.find("No events.jsonl"), std::string::npos);
  EXPECT_EQ(html.find("src=\"final.png\""), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/plots/planner.svg"));
}

TEST(Report, ComparesModesWithBandsSuccessAndAnImageGrid) {
  std::vector<std::string> dirs;
  for (int seed = 0; seed < 3; ++seed)
    dirs.push_back(makeRun("hap" + std::to_string(seed), "hap", "reached", seed, 10 + seed));
  for (int seed = 0; seed < 2; ++seed)
    dirs.push_back(makeRun("full" + std::to_string(seed), "full_tree",
                           seed == 0 ? "reached" : "timeout", seed, 50));
  const std::string out = ::testing::TempDir() + "/report_test/compare";
  fs::remove_all(out);
  const std::string html = slurp(writeComparisonReport(dirs, out));
  for (const char* id : {"memory", "success", "images", "runs"})
    EXPECT_NE(html.find("<section id=\"" + std::string(id) + "\">"), std::string::npos) << id;
  // success: hap 3 of 3, full_tree 1 of 2
  EXPECT_NE(
      html.find(
          "<td>hap</td><td class=\"n\">3</td><td class=\"n\">3</td><td class=\"n\">100 %</td>"),
      std::string::npos);
  EXPECT_NE(html.find("<td>full_tree</td><td class=\"n\">2</td><td class=\"n\">1</td><td "
                      "class=\"n\">50 %</td>"),
            std::string::npos);
  EXPECT_NE(html.find("timeout 1"), std::string::npos);
  for (int i = 0; i < 5; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "images/run%03d.png", i);
    EXPECT_TRUE(fs::exists(out + "/" + name)) << name;
    EXPECT_NE(html.find(name), std::string::npos);
  }
  if (gnuplotAvailable()) {
    const std::string mem = slurp(out + "/plots/memory.svg");
    EXPECT_NE(mem.find("hap (mean ± sd, 3 runs)"), std::string::npos);
    EXPECT_NE(mem.find("full_tree (mean ± sd, 2 runs)"), std::string::npos);
    EXPECT_TRUE(fs::exists(out + "/plots/nodes.svg"));
  }
}

TEST(RunFolder, BadContentIsOneLineNamingFileAndLine) {
  const std::string dir = makeRun("bad", "hap", "reached", 1, 10);
  write(dir + "/trajectory.csv",
        "t,x,y,z,roll,pitch,yaw,v,omega,ltr\n0,0,0,0,0,0,0,0,0,0\n0.1,0,zero,0,0,0,0,0,0,0\n");
  try {
    loadRunFolder(dir);
    FAIL() << "expected RunFolderError";
  } catch (const RunFolderError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.csv:3: y = 'zero' (expected a number)"),
              std::string::npos)
        << e.what();
  }
  write(dir + "/trajectory.csv", "t,x,y\n0,0,0\n");
  EXPECT_THROW(loadRunFolder(dir), RunFolderError);
  fs::remove(dir + "/trajectory.csv");
  // an outcome is one of the run's names (core/outcome.h), never a word of another version
  for (const char* o : {"\"slid\"", "\"traversed\"", "3"}) {
    write(dir + "/result.json", std::string("{\"outcome\": ") + o + "}\n");
    try {
      loadRunFolder(dir);
      FAIL() << "expected RunFolderError for " << o;
    } catch (const RunFolderError& e) {
      EXPECT_NE(std::string(e.what()).find("result.json: outcome = " + std::string(o) +
                                           ": expected one of reached, tipped, stuck"),
                std::string::npos)
          << e.what();
    }
  }
  write(dir + "/result.json", "{\"outcome\": \"fell_off\"}\n");
  EXPECT_EQ(loadRunFolder(dir).outcome, Outcome::fell_off);
  write(dir + "/result.json", "{}\n");
  EXPECT_FALSE(loadRunFolder(dir).outcome);
  EXPECT_EQ(loadRunFolder(dir).outcomeName(), "unknown");
  write(dir + "/result.json", "{ not json");
  EXPECT_THROW(loadRunFolder(dir), RunFolderError);
  EXPECT_THROW(loadRunFolder(dir + "/nowhere"), RunFolderError);
}

}  // namespace
}  // namespace hapsim::render
