// Every file in tests/scenarios/bad/ is a broken scenario whose first line says what the error
// must contain ("-- expect: ..."). Lines "-- env: VAR=value" and "-- args: --flag ..." may follow
// it for a case that needs them. Each must give exit 2, exactly one line on stderr naming the
// file, and leave no run folder behind.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/apps/cli_runner.h"

namespace fs = std::filesystem;
using hapsim::test::runHapsim;

namespace {

std::vector<fs::path> corpus() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(HAPSIM_BAD_SCENARIOS))
    if (e.path().extension() == ".lua") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

class BadScenario : public testing::TestWithParam<fs::path> {};

TEST_P(BadScenario, IsOneClearLineAndExitTwoWithNoRunFolder) {
  const fs::path file = GetParam();
  std::ifstream in(file);
  std::string first;
  std::getline(in, first);
  const std::string prefix = "-- expect: ";
  ASSERT_EQ(first.rfind(prefix, 0), 0u) << file << " lacks its '-- expect:' line";
  const std::string expect = first.substr(prefix.size());
  std::string env, args;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("-- env: ", 0) == 0)
      env.append(line.substr(8)).append(" ");
    else if (line.rfind("-- args: ", 0) == 0)
      args.append(" ").append(line.substr(9));
    else
      break;
  }

  const fs::path out = fs::path(testing::TempDir()) / ("bad_" + file.stem().string());
  fs::remove_all(out);
  const auto r = runHapsim(
      "run '" + file.string() + "' --out '" + out.string() + "' --no-render --quiet" + args, env);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(expect), std::string::npos) << "stderr: " << r.err << "expected: " << expect;
  EXPECT_NE(r.err.find(file.filename().string()), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "a run folder was left behind";
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadScenario, testing::ValuesIn(corpus()),
                         [](const testing::TestParamInfo<fs::path>& i) {
                           return i.param.stem().string();
                         });

// a precompiled chunk cannot carry an "-- expect:" line: made here, from luac's format
TEST(BadScenarioFile, APrecompiledScriptIsExitTwoAndOneLine) {
  const fs::path file = fs::path(testing::TempDir()) / "bytecode.lua";
  std::ofstream(file, std::ios::binary) << std::string("\x1bLua\x54\x00\x19\x93\r\n\x1a\n", 12);
  const fs::path out = fs::path(testing::TempDir()) / "bad_bytecode";
  fs::remove_all(out);
  const auto r =
      runHapsim("run '" + file.string() + "' --out '" + out.string() + "' --no-render --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err,
            file.string() + ": precompiled chunks are not accepted (expected Lua source text)\n");
  EXPECT_FALSE(fs::exists(out));
}

// a FIFO (or /dev/zero) as the script is refused before a byte is read
TEST(BadScenarioFile, AScriptThatIsNotARegularFileIsRefused) {
  const auto r = runHapsim("run /dev/zero --no-render --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("/dev/zero"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(BadScenarioFile, ABadLimitInTheEnvironmentNamesTheVariable) {
  const std::string file = std::string(HAPSIM_BAD_SCENARIOS) + "/typo_key.lua";
  const auto r = runHapsim("run '" + file + "' --no-render --quiet", "HAPSIM_LUA_MEMORY_MB=lots");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "HAPSIM_LUA_MEMORY_MB=lots: expected a positive number (at most 1e6)\n");
}

TEST(BadScenarioCorpus, HasAtLeastTwentyFiles) { EXPECT_GE(corpus().size(), 20u); }

}  // namespace
