// Every file in tests/scenarios/bad/ is a broken scenario whose first line says what the error
// must contain ("-- expect: ..."). Each must give exit 2, exactly one line on stderr naming the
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

  const fs::path out = fs::path(testing::TempDir()) / ("bad_" + file.stem().string());
  fs::remove_all(out);
  const auto r =
      runHapsim("run '" + file.string() + "' --out '" + out.string() + "' --no-render --quiet");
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

TEST(BadScenarioCorpus, HasAtLeastTwentyFiles) { EXPECT_GE(corpus().size(), 20u); }

}  // namespace
