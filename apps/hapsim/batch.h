#pragma once
// What the batch commands (sweep, benchmark, validate) share for running on clusters: the shard
// from `--shard I/N` or from a scheduler's environment, folder locks, a progress line, and the
// Slurm scripts `--emit-sbatch` writes (docs/cluster.md).

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace hapsim::cli {

/// Shard I of N (1-based) from "I/N", or with "env" from the scheduler's variables: Slurm
/// (SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_COUNT, optional
/// SLURM_ARRAY_TASK_STEP), Kubernetes Indexed Jobs (JOB_COMPLETION_INDEX with HAPSIM_SHARD_COUNT)
/// or AWS Batch array jobs (AWS_BATCH_JOB_ARRAY_INDEX with AWS_BATCH_JOB_ARRAY_SIZE or
/// HAPSIM_SHARD_COUNT). Throws InputError naming `flag` (and the variables) on bad input.
std::pair<int, int> parseShard(const std::string& s, const char* flag = "--shard");

/// Takes an flock on `path` (created when missing) for the rest of this process. `shared` takes
/// a shared lock; `wait` blocks until it is free, otherwise a held lock throws InputError naming
/// `what` and the pid that holds it.
void lockFile(const std::filesystem::path& path, bool shared, bool wait, const std::string& what);

/// An exclusive flock held while it lives (blocks until free): for writes several shards make.
class ScopedLock {
 public:
  explicit ScopedLock(const std::filesystem::path& path);
  ~ScopedLock();
  ScopedLock(const ScopedLock&) = delete;
  ScopedLock& operator=(const ScopedLock&) = delete;

 private:
  int fd_ = -1;
};

/// Progress over `total` items on stderr: on a terminal one line rewritten in place with the
/// share done, the elapsed time and an estimate of the time left; otherwise one plain line per
/// finished item ("[k/total] text"), as CI logs and Slurm output files want.
class Progress {
 public:
  explicit Progress(size_t total);
  /// One more item finished; `text` says which and how it ended.
  void step(const std::string& text);
  /// `done` of the total finished (for work that is polled, not reported item by item); prints
  /// only on a terminal.
  void set(size_t done);
  /// Redraws the terminal line (the elapsed time moves on) at most once a second.
  void tick() { set(done_); }
  /// Ends the terminal line.
  void finish();

 private:
  void draw(const std::string& text);

  size_t total_, done_ = 0;
  std::string last_;  // what the last finished item said
  bool tty_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point t0_, last_draw_;
};

/// What `--emit-sbatch N` writes for one batch command.
struct SbatchJob {
  std::string name;           // job name: hapsim-<command>-<name>
  std::filesystem::path out;  // the batch folder; the scripts go to <out>/slurm/
  // the full command without --jobs and --shard, its paths as the user gave them: the scripts
  // cd to this process's folder first, and the runs record those paths (scenario, script), so
  // a shard's results equal a local run's
  std::vector<std::string> command;
  int tasks = 1;                    // array tasks (shards)
  int cpus = 1;                     // per task: --cpus-per-task and --jobs
  int merge_cpus = 1;               // for the merge job
  std::vector<std::string> before;  // run by submit.sh before submitting (or empty)
};

/// Writes <out>/slurm/array.sbatch (one shard per array task, `--shard env`), merge.sbatch (the
/// same command with --merge) and submit.sh (submits both, the merge with
/// --dependency=afterany on the array, passing its arguments to both sbatch calls). Returns the
/// path of submit.sh.
std::filesystem::path writeSbatch(const SbatchJob& job);

/// `s` quoted for a POSIX shell.
std::string shellQuote(const std::string& s);

/// Lists up to a screenful of `ids` on stderr after `head`, and all of them in `file` (one a
/// line); with none, removes `file`.
void reportMissing(const std::string& head, const std::vector<std::string>& ids,
                   const std::filesystem::path& file);

}  // namespace hapsim::cli
