// Sweeps, benchmarks and validations split for clusters, through the real binary: --shard env,
// shard exit codes, --merge, --emit-sbatch, validate --plan-only / --shard (docs/cluster.md).
// The real Slurm run is scripts/slurm-smoke.sh (ctest label slurm).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/apps/cli_runner.h"
#include "tests/scenarios/tiny_inputs.h"

namespace fs = std::filesystem;
using hapsim::test::runHapsim;
using hapsim::test::slurp;

namespace {

// no scheduler variables from the environment the tests run in
constexpr const char* kNoScheduler =
    "env -u SLURM_ARRAY_TASK_ID -u SLURM_ARRAY_TASK_MIN -u SLURM_ARRAY_TASK_COUNT "
    "-u SLURM_ARRAY_TASK_STEP -u JOB_COMPLETION_INDEX -u HAPSIM_SHARD_COUNT "
    "-u AWS_BATCH_JOB_ARRAY_INDEX -u AWS_BATCH_JOB_ARRAY_SIZE";

// four runs, one of which times out (an outcome, not a failure)
fs::path sweepDir() {
  const fs::path d = fs::path(testing::TempDir()) / "cluster_case";
  fs::create_directories(d);
  hapsim::test::writeFlatScenario(d / "flat.lua");
  std::ofstream(d / "sweep.lua") << R"(
return {
  name = "cluster",
  runs = { { scenario = "flat.lua", label = "east", seeds = { 1, 2 } },
           { scenario = "flat.lua", label = "short", set = { ["limits.sim_time_s"] = 1 },
             seeds = { 3 } },
           { scenario = "flat.lua", label = "north", set = { ["goal.y"] = 1 }, seeds = { 4 } } },
}
)";
  return d;
}

std::string sweepCmd(const fs::path& d, const fs::path& out) {
  return "sweep '" + (d / "sweep.lua").string() + "' --out '" + out.string() + "' --jobs 2 ";
}

TEST(Cluster, ShardEnvReadsSlurmKubernetesAndAwsBatch) {
  const fs::path d = sweepDir(), out = d / "out_env";
  fs::remove_all(out);
  ASSERT_EQ(runHapsim(sweepCmd(d, out), kNoScheduler).exit_code, 0);  // all done: shards run none
  const std::string cmd = sweepCmd(d, out) + "--shard env";
  const std::string env = std::string(kNoScheduler) + " ";
  struct Case {
    std::string vars, shard;
  };
  for (const Case& c : {
           Case{"SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_COUNT=2", "2/2"},
           Case{"SLURM_ARRAY_TASK_ID=7 SLURM_ARRAY_TASK_MIN=3 SLURM_ARRAY_TASK_COUNT=3 "
                "SLURM_ARRAY_TASK_STEP=2",
                "3/3"},
           Case{"JOB_COMPLETION_INDEX=0 HAPSIM_SHARD_COUNT=4", "1/4"},
           Case{"AWS_BATCH_JOB_ARRAY_INDEX=2 AWS_BATCH_JOB_ARRAY_SIZE=3", "3/3"},
           Case{"AWS_BATCH_JOB_ARRAY_INDEX=1 HAPSIM_SHARD_COUNT=2", "2/2"},
       }) {
    const auto r = runHapsim(cmd, env + c.vars);
    EXPECT_EQ(r.exit_code, 0) << c.vars << ": " << r.err;
    EXPECT_NE(r.err.find("shard " + c.shard + " has"), std::string::npos) << c.vars << r.err;
  }
  // none set: one line naming the variables, exit 2
  const auto none = runHapsim(cmd, kNoScheduler);
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("SLURM_ARRAY_TASK_ID"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("JOB_COMPLETION_INDEX"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("AWS_BATCH_JOB_ARRAY_INDEX"), std::string::npos) << none.err;
  EXPECT_EQ(std::count(none.err.begin(), none.err.end(), '\n'), 1) << none.err;
  // a count missing, an index past the count, a value that is no number
  for (const char* vars : {"JOB_COMPLETION_INDEX=0",
                           "SLURM_ARRAY_TASK_ID=4 SLURM_ARRAY_TASK_MIN=0 "
                           "SLURM_ARRAY_TASK_COUNT=4",
                           "AWS_BATCH_JOB_ARRAY_INDEX=x AWS_BATCH_JOB_ARRAY_SIZE=2"}) {
    const auto r = runHapsim(cmd, env + vars);
    EXPECT_EQ(r.exit_code, 2) << vars;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << vars << r.err;
  }
}

TEST(Cluster, AShardExitsZeroWhateverTheOutcomesAndStrictKeepsTheOldRule) {
  const fs::path d = sweepDir(), out = d / "out_strict";
  fs::remove_all(out);
  const auto r = runHapsim(sweepCmd(d, out) + "--shard 2/2");  // east-s2 and north-s4
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto first = runHapsim(sweepCmd(d, out) + "--shard 1/2");  // east-s1 and short-s3
  EXPECT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.err.find("short-s3: timeout"), std::string::npos) << first.err;
  EXPECT_EQ(runHapsim(sweepCmd(d, out) + "--strict").exit_code, 1);  // a run timed out
}

TEST(Cluster, MergeStartsNothingAndListsWhatIsMissing) {
  const fs::path d = sweepDir(), out = d / "out_merge", whole = d / "out_whole";
  fs::remove_all(out);
  fs::remove_all(whole);
  // no folder yet: nothing to merge
  EXPECT_EQ(runHapsim(sweepCmd(d, out) + "--merge").exit_code, 2);
  ASSERT_EQ(runHapsim(sweepCmd(d, out) + "--shard 1/2").exit_code, 0);
  const auto half = runHapsim(sweepCmd(d, out) + "--merge");
  EXPECT_EQ(half.exit_code, 1) << half.err;
  EXPECT_NE(half.err.find("2 of 4 runs missing: east-s2 north-s4"), std::string::npos) << half.err;
  EXPECT_EQ(slurp(out / "missing.txt"), "east-s2\nnorth-s4\n");
  EXPECT_FALSE(fs::exists(out / "runs" / "east-s2"));  // started nothing
  ASSERT_EQ(runHapsim(sweepCmd(d, out) + "--shard 2/2").exit_code, 0);
  const auto all = runHapsim(sweepCmd(d, out) + "--merge");
  EXPECT_EQ(all.exit_code, 0) << all.err;
  EXPECT_FALSE(fs::exists(out / "missing.txt"));
  ASSERT_EQ(runHapsim(sweepCmd(d, whole)).exit_code, 0);
  // the same rows as one machine's, in the sweep's order (wall-clock fields aside: compared by
  // scripts/compare_runs.py in the Slurm smoke test)
  std::ifstream a(out / "results.jsonl"), b(whole / "results.jsonl");
  int rows = 0;
  for (std::string la, lb; std::getline(a, la) && std::getline(b, lb); ++rows) {
    nlohmann::json ja = nlohmann::json::parse(la), jb = nlohmann::json::parse(lb);
    for (const char* k : {"wall_time_s", "rtf", "planner_tick_ms_p50", "planner_tick_ms_p99",
                          "planner_cpu_ms_p50", "planner_cpu_ms_p99"}) {
      ja.erase(k);
      jb.erase(k);
    }
    EXPECT_EQ(ja, jb);
  }
  EXPECT_EQ(rows, 4);
}

TEST(Cluster, ShardsShareAFolderAWholeSweepIsRefusedBesideThem) {
  const fs::path d = sweepDir(), out = d / "out_shared";
  fs::remove_all(out);
  fs::create_directories(out);
  std::ofstream(out / ".hapsim") << "";
  // a shard that holds the folder: flock(1) keeps a shared lock on .lock while it sleeps
  const std::string lock = (out / ".lock").string();
  ASSERT_EQ(std::system(("flock -s '" + lock + "' sleep 4 & sleep 0.5").c_str()), 0);
  const auto whole = runHapsim(sweepCmd(d, out));
  EXPECT_EQ(whole.exit_code, 2) << whole.err;
  EXPECT_NE(whole.err.find("another hapsim sweep"), std::string::npos) << whole.err;
  EXPECT_EQ(runHapsim(sweepCmd(d, out) + "--merge").exit_code, 2);
  const auto shard = runHapsim(sweepCmd(d, out) + "--shard 1/2");
  EXPECT_EQ(shard.exit_code, 0) << shard.err;
}

TEST(Cluster, EmitSbatchWritesAnArrayAndAnAfteranyMerge) {
  const fs::path d = sweepDir(), out = d / "out_sbatch";
  fs::remove_all(out);
  const auto r = runHapsim(sweepCmd(d, out) + "--emit-sbatch 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "runs"));  // ran nothing
  const std::string array = slurp(out / "slurm" / "array.sbatch");
  const std::string merge = slurp(out / "slurm" / "merge.sbatch");
  const std::string submit = slurp(out / "slurm" / "submit.sh");
  EXPECT_NE(array.find("#SBATCH --array=0-2\n"), std::string::npos) << array;
  EXPECT_NE(array.find("#SBATCH --cpus-per-task=2\n"), std::string::npos) << array;
  EXPECT_NE(array.find("--shard env\n"), std::string::npos) << array;
  EXPECT_NE(merge.find(" --merge\n"), std::string::npos) << merge;
  EXPECT_NE(submit.find("--dependency=afterany:"), std::string::npos) << submit;
  for (const char* f : {"array.sbatch", "merge.sbatch", "submit.sh"})
    EXPECT_EQ(std::system(("bash -n '" + (out / "slurm" / f).string() + "'").c_str()), 0) << f;
  EXPECT_EQ(runHapsim(sweepCmd(d, out) + "--emit-sbatch 2 --merge").exit_code, 2);
}

TEST(Cluster, ATerminalGetsAProgressLineWithAnEtaALogPlainLines) {
  const fs::path d = sweepDir(), tty = d / "out_tty", log = d / "out_log";
  fs::remove_all(tty);
  fs::remove_all(log);
  // script(1) gives the sweep a terminal; its output (stdout and stderr) lands in a file
  const fs::path typed = d / "tty.txt";
  const std::string cmd = "'" HAPSIM_BINARY "' " + sweepCmd(d, tty) + "--shard 1/4";
  ASSERT_EQ(
      std::system(("script -qec \"" + cmd + "\" /dev/null >'" + typed.string() + "'").c_str()), 0);
  const std::string screen = slurp(typed);
  EXPECT_NE(screen.find("\r\033[K[1/1] 100%"), std::string::npos) << screen;
  EXPECT_NE(screen.find("elapsed, done  last: east-s1: reached"), std::string::npos) << screen;
  const auto plain = runHapsim(sweepCmd(d, log) + "--shard 1/4");
  EXPECT_EQ(plain.exit_code, 0);
  EXPECT_NE(plain.err.find("\n[1/1] east-s1: reached\n"), std::string::npos) << plain.err;
  EXPECT_EQ(plain.err.find("ETA"), std::string::npos) << plain.err;
  EXPECT_EQ(plain.err.find('\r'), std::string::npos) << plain.err;
}

TEST(Cluster, ValidateShardsAndMergeGiveTheOneMachineBytes) {
  const fs::path d = sweepDir(), one = d / "v_one", split = d / "v_split";
  fs::remove_all(one);
  fs::remove_all(split);
  std::ofstream(d / "tiny.lua") << hapsim::test::tinyValidateScript(false);
  const std::string base = "validate '" + (d / "tiny.lua").string() + "' --out '";
  ASSERT_EQ(runHapsim(base + one.string() + "' --jobs 2").exit_code, 0);
  const std::string cmd = base + split.string() + "' --jobs 1 ";
  EXPECT_EQ(runHapsim(cmd + "--merge").exit_code, 2);  // no plan yet
  const auto plan = runHapsim(cmd + "--plan-only");
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  EXPECT_NE(plan.err.find("10 edges in 3 chunks"), std::string::npos) << plan.err;
  EXPECT_FALSE(fs::exists(split / "parts" / "chunk-00000.json"));
  const std::string env = std::string(kNoScheduler) + " HAPSIM_SHARD_COUNT=2 ";
  ASSERT_EQ(runHapsim(cmd + "--shard env", env + "JOB_COMPLETION_INDEX=1").exit_code, 0);
  EXPECT_FALSE(fs::exists(split / "validation.json"));  // a shard merges nothing
  const auto half = runHapsim(cmd + "--merge");
  EXPECT_EQ(half.exit_code, 1) << half.err;
  EXPECT_NE(half.err.find("2 of 3 chunks missing: chunk-00000 chunk-00002"), std::string::npos)
      << half.err;
  ASSERT_EQ(runHapsim(cmd + "--shard env", env + "JOB_COMPLETION_INDEX=0").exit_code, 0);
  const auto merged = runHapsim(cmd + "--merge");
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(slurp(one / "validation.json"), slurp(split / "validation.json"));
  EXPECT_EQ(slurp(one / "edges.csv"), slurp(split / "edges.csv"));
  // a validate array: the plan before the array, the merge after it
  const auto emit = runHapsim(cmd + "--emit-sbatch 2");
  ASSERT_EQ(emit.exit_code, 0) << emit.err;
  EXPECT_NE(slurp(split / "slurm" / "submit.sh").find("--plan-only"), std::string::npos);
  EXPECT_NE(slurp(split / "slurm" / "array.sbatch").find("--shard env"), std::string::npos);
}

}  // namespace
