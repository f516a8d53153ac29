#include <gtest/gtest.h>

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
