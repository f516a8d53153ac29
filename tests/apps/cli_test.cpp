#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "tests/apps/cli_runner.h"

using hapsim::test::runHapsim;

TEST(Cli, HelpExitsZeroAndListsCommands) {
  const auto r = runHapsim("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("hapsim"), std::string::npos);
}

TEST(Cli, UnknownCommandIsUsageErrorTwo) {
  const auto r = runHapsim("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("frobnicate"), std::string::npos);
}

TEST(Cli, NoCommandIsUsageErrorTwo) { EXPECT_EQ(runHapsim("").exit_code, 2); }

namespace {

namespace fs = std::filesystem;

// a run folder whose result.json is `text` (or a FIFO when `fifo`)
std::string hostileRunFolder(const std::string& name, const std::string& text, bool fifo = false) {
  const fs::path d = fs::path(testing::TempDir()) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  if (fifo)
    EXPECT_EQ(::mkfifo((d / "result.json").c_str(), 0644), 0);
  else
    std::ofstream(d / "result.json") << text;
  return d.string();
}

}  // namespace

TEST(Cli, ReportRefusesDeeplyNestedJsonAtOnce) {
  const std::string dir = hostileRunFolder("report_deep", std::string(300000, '['));
  const auto r = runHapsim("report '" + dir + "' --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("result.json: nested deeper than 128 levels"), std::string::npos) << r.err;
}

TEST(Cli, ReportNeverOpensAFifoAsResultJson) {
  const std::string dir = hostileRunFolder("report_fifo", "", true);
  const auto r = runHapsim("report '" + dir + "' --quiet");  // would block in open() if it tried
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("result.json: not a regular file"), std::string::npos) << r.err;
}

TEST(Cli, AFramePeriodBelowTheFloorIsUsageErrorTwo) {
  const auto r = runHapsim("demo --frames-every 1e-9 --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--frames-every: expected 0 (no frames) or a period in [0.05, 3600] s"),
            std::string::npos)
      << r.err;
}
