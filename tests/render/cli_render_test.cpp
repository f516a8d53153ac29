// The render side of the CLI: `hapsim demo` writes final.png and report.html, `--no-render` works
// where EGL is missing, `hapsim report` rebuilds and compares. Runs the real binary, no DISPLAY.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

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

}  // namespace
