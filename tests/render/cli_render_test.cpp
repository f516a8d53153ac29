// The render side of the CLI: `hapsim demo` writes final.png and report.html, `--no-render` works
// where EGL is missing, `hapsim report` rebuilds and compares. Runs the real binary, no DISPLAY.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "render/image.h"
#include "tests/apps/cli_runner.h"

namespace {

namespace fs = std::filesystem;
using hapsim::test::runHapsim;

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// makes EGL unavailable for one command: glvnd finds no vendor library
const std::string kNoEgl =
    "env -u DISPLAY __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/egl_vendor.json";

// runHapsim with an environment prefix (`env …`) in front of the binary
hapsim::test::CliResult runHapsimEnv(const std::string& env, const std::string& args) {
  const std::string out = testing::TempDir() + "render_cli.out",
                    err = testing::TempDir() + "render_cli.err";
  std::string cmd = env;
  cmd += " '";
  cmd += HAPSIM_BINARY;
  cmd += "' " + args + " >'" + out + "' 2>'" + err + "' </dev/null";
  const int status = std::system(cmd.c_str());
  hapsim::test::CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

TEST(CliRender, DemoWritesFinalPngAndReport) {
  const std::string out = testing::TempDir() + "render_demo";
  fs::remove_all(out);
  const auto r = runHapsim("demo --quiet --image-size 256 --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const hapsim::render::Image img = hapsim::render::readPng(out + "/final.png");
  EXPECT_EQ(img.width, 256);
  EXPECT_EQ(img.height, 256);
  const std::string html = slurp(out + "/report.html");
  EXPECT_NE(html.find("src=\"final.png\""), std::string::npos);
  EXPECT_NE(html.find("<section id=\"stability\">"), std::string::npos);
  EXPECT_TRUE(fs::exists(out + "/trajectory.csv"));
  EXPECT_TRUE(fs::exists(out + "/result.json"));
}

std::string jsonString(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\": \"";
  const size_t at = json.find(k);
  if (at == std::string::npos) return "";
  const size_t from = at + k.size();
  return json.substr(from, json.find('"', from) - from);
}

// pixels of `img` that are not the background: what the drawn layers cover
int drawnPixels(const hapsim::render::Image& img) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto p = img.pixel(x, y);
      n += std::abs(p[0] - 237) + std::abs(p[1] - 237) + std::abs(p[2] - 235) > 12;
    }
  return n;
}

TEST(CliRender, FramesShowThePlannerAsItWasAndLeaveTheRunAsItIs) {
  // only the tree is drawn: a frame made after the run from trajectory.csv would be blank
  const std::string out = testing::TempDir() + "render_live",
                    plain = testing::TempDir() + "render_live_plain";
  fs::remove_all(out), fs::remove_all(plain);
  const std::string run = "demo --quiet --set limits.sim_time_s=6 --out '";
  auto r = runHapsim(run + out + "' --frames-every 2 --image-size 128 --layers tree");
  ASSERT_EQ(r.exit_code, 1) << r.err;  // a timeout
  // t = 0.5 (settled), 2, 4 and the end
  for (const char* f : {"000000", "000001", "000002", "000003"})
    EXPECT_TRUE(fs::exists(out + "/frames/" + f + ".png")) << f;
  EXPECT_FALSE(fs::exists(out + "/frames/000004.png"));
  const auto f1 = hapsim::render::readPng(out + "/frames/000001.png");
  const auto f2 = hapsim::render::readPng(out + "/frames/000002.png");
  EXPECT_EQ(f1.width, 128);
  EXPECT_GT(drawnPixels(f1), 50) << "no tree in the frame at t = 2 s";
  EXPECT_GT(drawnPixels(f2), 50) << "no tree in the frame at t = 4 s";
  EXPECT_NE(f1.rgb, f2.rgb) << "the tree did not change between frames";
  // drawing frames does not change the run
  r = runHapsim(run + plain + "' --no-render");
  ASSERT_EQ(r.exit_code, 1) << r.err;
  const std::string a = jsonString(slurp(out + "/result.json"), "trajectory_hash"),
                    b = jsonString(slurp(plain + "/result.json"), "trajectory_hash");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_FALSE(fs::exists(plain + "/frames"));
}

TEST(CliRender, NoRenderWorksWithoutEglAndRenderingSaysWhy) {
  const std::string out = testing::TempDir() + "render_noegl";
  fs::remove_all(out);
  auto r = runHapsimEnv(kNoEgl, "demo --quiet --no-render --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out + "/final.png"));
  EXPECT_NE(slurp(out + "/report.html").find("--no-render"), std::string::npos);

  r = runHapsimEnv(kNoEgl, "demo --quiet --image-size 128 --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("EGL"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--no-render"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(fs::exists(out + "/report.html"));
}

TEST(CliRender, ReportRebuildsAndCompares) {
  const std::string a = testing::TempDir() + "render_rep_a",
                    b = testing::TempDir() + "render_rep_b";
  const std::string cmp = testing::TempDir() + "render_rep_cmp";
  fs::remove_all(a), fs::remove_all(b), fs::remove_all(cmp);
  ASSERT_EQ(runHapsim("demo --quiet --no-render --out '" + a + "'").exit_code, 0);
  ASSERT_EQ(
      runHapsim("demo --quiet --no-render --set limits.sim_time_s=5 --out '" + b + "'").exit_code,
      1);
  fs::remove(a + "/report.html");
  const auto r = runHapsim("report --quiet '" + a + "' '" + b + "' --out '" + cmp + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(a + "/report.html"));
  const std::string html = slurp(cmp + "/report.html");
  EXPECT_NE(html.find("<section id=\"success\">"), std::string::npos);
  EXPECT_NE(html.find("timeout 1"), std::string::npos);
}

TEST(CliRender, BadInputIsExitTwoWithOneLine) {
  const std::string out = testing::TempDir() + "render_bad";
  auto r = runHapsim("demo --quiet --no-render --layers terrain,trees --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown layer 'trees'"), std::string::npos) << r.err;
  fs::create_directories(out + "_empty");
  r = runHapsim("report '" + out + "_empty'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("result.json"), std::string::npos) << r.err;
}

// the frame-cost part of `bench render` (no runs): one JSON object with the frame's numbers
TEST(CliRender, BenchRenderPrintsTheFrameCost) {
  const auto r = runHapsim("bench render --json --repeats 0 --frames 2 --size 128");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["size_px"].get<int>(), 128);
  EXPECT_GT(j["frame_ms"].get<double>(), 0.0);
  EXPECT_GT(j["png_ms"].get<double>(), 0.0);
  EXPECT_GT(j["png_kb"].get<double>(), 1.0);
  EXPECT_FALSE(j["renderer"].get<std::string>().empty());
  EXPECT_EQ(j["render_share_target"].get<double>(), 0.10);
  EXPECT_TRUE(j["render_share"].is_null()) << "no runs, so no share (not a 0)";
  EXPECT_TRUE(j["share_run"]["render_shares"].empty());
}

}  // namespace
