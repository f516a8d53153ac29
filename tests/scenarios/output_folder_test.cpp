// Output folders: hapsim writes only where it may, and a run that fails leaves nothing behind.

#include "scenarios/output_folder.h"

#include <gtest/gtest.h>
#include <sys/mount.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/input_error.h"
#include "scenarios/atomic_file.h"
#include "tests/apps/cli_runner.h"

namespace fs = std::filesystem;
using hapsim::test::runHapsim;

namespace hapsim {
namespace {

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) / ("outdir_" + name);
  fs::remove_all(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(OutputFolder, ClaimCreatesAndMarksAndAMarkedFolderCanBeClaimedAgain) {
  const fs::path d = fresh("claim") / "a" / "b";
  EXPECT_TRUE(claimFolder(d.string(), false));
  EXPECT_TRUE(fs::exists(d / ".hapsim"));
  std::ofstream(d / "result.json") << "{}";
  EXPECT_FALSE(claimFolder(d.string(), false));
}

TEST(OutputFolder, AUsersFolderOrAFileIsRefusedAndLeftAlone) {
  const fs::path d = fresh("user");
  fs::create_directories(d);
  std::ofstream(d / "scenario.lua") << "mine";
  try {
    claimFolder(d.string(), false);
    FAIL() << "claimed a folder hapsim did not write";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hapsim did not write it"), std::string::npos);
  }
  EXPECT_EQ(slurp(d / "scenario.lua"), "mine");
  EXPECT_FALSE(fs::exists(d / ".hapsim"));
  std::ofstream(d / "file") << "x";
  EXPECT_THROW(claimFolder((d / "file").string(), true), InputError);
}

TEST(OutputFolder, AnUncommittedRunRemovesOnlyWhatItWrote) {
  const fs::path made = fresh("made");
  { RunFolderWriter w(made.string(), false); }
  EXPECT_FALSE(fs::exists(made));  // it made the folder: all of it goes

  const fs::path forced = fresh("forced");
  fs::create_directories(forced);
  std::ofstream(forced / "notes.txt") << "mine";
  {
    RunFolderWriter w(forced.string(), true);
    std::ofstream(forced / "trajectory.csv") << "t\n";
    fs::create_directories(forced / "frames");
  }
  EXPECT_EQ(slurp(forced / "notes.txt"), "mine");
  EXPECT_FALSE(fs::exists(forced / "trajectory.csv"));
  EXPECT_FALSE(fs::exists(forced / "frames"));

  const fs::path kept = fresh("kept");
  {
    RunFolderWriter w(kept.string(), false);
    std::ofstream(kept / "result.json") << "{}";
    w.commit();
  }
  EXPECT_TRUE(fs::exists(kept / "result.json"));
}

// A small tmpfs stands in for a full disk (needs root; skipped where mounting is not allowed).
class FullDisk : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fresh("tmpfs");
    fs::create_directories(dir_);
    // 64 KB: a few files, not a run's trajectory and pictures
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, "size=64k") != 0)
      GTEST_SKIP() << "cannot mount a tmpfs here (not root?)";
    mounted_ = true;
  }
  void TearDown() override {
    if (mounted_) ::umount(dir_.c_str());
  }
  fs::path dir_;
  bool mounted_ = false;
};

TEST_F(FullDisk, AWriteThatDoesNotFitNamesTheFileAndLeavesNoTemporary) {
  const std::string big(1 << 20, 'x');
  try {
    writeFileAtomic((dir_ / "big.csv").string(), big);
    FAIL() << "1 MB fitted in 64 KB";
  } catch (const WriteError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot write " + (dir_ / "big.csv").string() + ": No space left on device");
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(FullDisk, ARunThatCannotBeWrittenExitsThreeAndLeavesNoRunFolder) {
  const fs::path script = fresh("full_script.lua");
  std::ofstream(script) << R"(
return {
  terrain = { generate = { kind = "flat", size = 12 } },
  start = { x = -2, y = 0 }, goal = { x = 2, y = 0 },
  limits = { sim_time_s = 60 },
}
)";
  const fs::path out = dir_ / "run";
  const auto r = runHapsim("run '" + script.string() + "' --out '" + out.string() + "' --quiet");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "a half-written run folder was left";
}

TEST(OutputFolder, RunRefusesAUsersFolderBeforeItSimulates) {
  const fs::path d = fresh("cli_user");
  fs::create_directories(d / "frames");
  std::ofstream(d / "result.json") << "theirs";
  std::ofstream(d / "frames" / "000000.png") << "theirs";
  const std::string script = std::string(HAPSIM_BAD_SCENARIOS) + "/../../../scenarios/demo.lua";
  const auto r = runHapsim("run '" + script + "' --out '" + d.string() + "' --no-render --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--out " + d.string() + ": the folder is not empty"), std::string::npos)
      << r.err;
  EXPECT_EQ(slurp(d / "result.json"), "theirs");
  EXPECT_EQ(slurp(d / "frames" / "000000.png"), "theirs");
}

}  // namespace
}  // namespace hapsim
