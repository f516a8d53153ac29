#include "apps/hapsim/batch.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "core/input_error.h"
#include "scenarios/atomic_file.h"

namespace hapsim::cli {

namespace fs = std::filesystem;

namespace {

// ids listed on stderr before "... and K more"
constexpr size_t kMissingShown = 20;
// a terminal's progress line is redrawn at most this often (s), besides each finished item
constexpr double kRedrawEveryS = 1.0;

const char* envValue(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}

// the integer in variable `name` (which `by` needs), at least `lo`
long envInt(const char* name, long lo, const char* by) {
  const char* v = envValue(name);
  if (!v)
    throw InputError(std::string("--shard env: ") + by + " is set but " + name +
                     " is not (expected both)");
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v, &end, 10);
  if (errno || end == v || *end || x < lo)
    throw InputError(std::string("--shard env: ") + name + "=" + v +
                     ": expected an integer >= " + std::to_string(lo));
  return x;
}

std::pair<int, int> checked(long index0, long count, const std::string& from) {
  if (index0 < 0 || index0 >= count)
    throw InputError("--shard env: " + from + " is shard " + std::to_string(index0 + 1) + " of " +
                     std::to_string(count) + ": expected 1 to " + std::to_string(count));
  return {static_cast<int>(index0 + 1), static_cast<int>(count)};
}

std::pair<int, int> shardFromEnv() {
  if (envValue("SLURM_ARRAY_TASK_ID")) {
    const long id = envInt("SLURM_ARRAY_TASK_ID", 0, "SLURM_ARRAY_TASK_ID");
    const long min = envInt("SLURM_ARRAY_TASK_MIN", 0, "SLURM_ARRAY_TASK_ID");
    const long count = envInt("SLURM_ARRAY_TASK_COUNT", 1, "SLURM_ARRAY_TASK_ID");
    const long step = envValue("SLURM_ARRAY_TASK_STEP")
                          ? envInt("SLURM_ARRAY_TASK_STEP", 1, "SLURM_ARRAY_TASK_ID")
                          : 1;
    const std::string from = "SLURM_ARRAY_TASK_ID=" + std::to_string(id) +
                             " (SLURM_ARRAY_TASK_MIN=" + std::to_string(min) +
                             ", SLURM_ARRAY_TASK_STEP=" + std::to_string(step) + ")";
    if ((id - min) % step != 0)
      throw InputError("--shard env: " + from + " is not on the array's step");
    return checked((id - min) / step, count, from);
  }
  if (envValue("JOB_COMPLETION_INDEX")) {
    const long index = envInt("JOB_COMPLETION_INDEX", 0, "JOB_COMPLETION_INDEX");
    const long count = envInt("HAPSIM_SHARD_COUNT", 1, "JOB_COMPLETION_INDEX");
    return checked(index, count, "JOB_COMPLETION_INDEX=" + std::to_string(index));
  }
  if (envValue("AWS_BATCH_JOB_ARRAY_INDEX")) {
    const long index = envInt("AWS_BATCH_JOB_ARRAY_INDEX", 0, "AWS_BATCH_JOB_ARRAY_INDEX");
    const long count = envValue("AWS_BATCH_JOB_ARRAY_SIZE")
                           ? envInt("AWS_BATCH_JOB_ARRAY_SIZE", 1, "AWS_BATCH_JOB_ARRAY_INDEX")
                           : envInt("HAPSIM_SHARD_COUNT", 1, "AWS_BATCH_JOB_ARRAY_INDEX");
    return checked(index, count, "AWS_BATCH_JOB_ARRAY_INDEX=" + std::to_string(index));
  }
  throw InputError(
      "--shard env: no shard in the environment (expected SLURM_ARRAY_TASK_ID with "
      "SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT, JOB_COMPLETION_INDEX with "
      "HAPSIM_SHARD_COUNT, or AWS_BATCH_JOB_ARRAY_INDEX with AWS_BATCH_JOB_ARRAY_SIZE)");
}

std::string clock(double s) {
  const long t = static_cast<long>(s + 0.5);
  char b[32];
  if (t >= 3600)
    std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else
    std::snprintf(b, sizeof b, "%ld:%02ld", t / 60, t % 60);
  return b;
}

void writeScript(const fs::path& p, const std::string& text) {
  writeFileAtomic(p.string(), text);
  fs::permissions(p, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
}

std::string joined(const std::vector<std::string>& args) {
  std::string s;
  for (const std::string& a : args) {
    if (!s.empty()) s += ' ';
    s += shellQuote(a);
  }
  return s;
}

}  // namespace

std::pair<int, int> parseShard(const std::string& s, const char* flag) {
  if (s == "env") return shardFromEnv();
  int i = 0, n = 0;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%d/%d%c", &i, &n, &tail) != 2 || n < 1 || i < 1 || i > n)
    throw InputError(std::string(flag) + " " + s +
                     ": expected I/N with 1 <= I <= N (e.g. 2/4), or env");
  return {i, n};
}

void lockFile(const fs::path& path, bool shared, bool wait, const std::string& what) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError(what + ": cannot create " + path.string() + ": " + std::strerror(errno));
  if (::flock(fd, (shared ? LOCK_SH : LOCK_EX) | (wait ? 0 : LOCK_NB)) != 0) {
    char pid[32] = {0};
    const ssize_t n = ::pread(fd, pid, sizeof pid - 1, 0);
    ::close(fd);
    throw InputError(what + ": another hapsim sweep " +
                     (n > 0 ? "(pid " + std::string(pid, static_cast<size_t>(n)) + ")"
                            : std::string("or its shards")) +
                     " is writing this folder; wait for it or stop it first");
  }
  // an exclusive holder leaves its pid for the message of a second process; shared holders
  // (shards) clear it, so that message never names a sweep that has ended
  const std::string me = shared ? "" : std::to_string(::getpid());
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, me.data(), me.size(), 0) < 0) {
    // only the message depends on it; the lock itself holds
  }
  // fd stays open (and the lock held) until the process ends
}

ScopedLock::ScopedLock(const fs::path& path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error("cannot create " + path.string() + ": " + std::strerror(errno));
  while (::flock(fd_, LOCK_EX) != 0 && errno == EINTR) {
  }
}

ScopedLock::~ScopedLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

Progress::Progress(size_t total)
    : total_(total), tty_(::isatty(STDERR_FILENO) == 1), t0_(std::chrono::steady_clock::now()) {}

void Progress::draw(const std::string& text) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  std::string eta = "ETA --:--";
  if (done_ > 0 && done_ < total_)
    eta =
        "ETA " + clock(elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_));
  else if (done_ >= total_)
    eta = "done";
  std::fprintf(stderr, "\r\033[K[%zu/%zu] %3.0f%%  %s elapsed, %s%s%s", done_, total_,
               total_ ? 100.0 * static_cast<double>(done_) / static_cast<double>(total_) : 100.0,
               clock(elapsed).c_str(), eta.c_str(), text.empty() ? "" : "  last: ", text.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::step(const std::string& text) {
  ++done_;
  last_ = text;
  last_draw_ = std::chrono::steady_clock::now();
  if (tty_)
    draw(text);
  else
    std::fprintf(stderr, "[%zu/%zu] %s\n", done_, total_, text.c_str());
}

void Progress::set(size_t done) {
  if (!tty_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done == done_ && std::chrono::duration<double>(now - last_draw_).count() < kRedrawEveryS)
    return;
  last_draw_ = now;
  done_ = done;
  draw(last_);
}

void Progress::finish() {
  if (tty_ && drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

std::string shellQuote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-./=:,+@%") == std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

fs::path writeSbatch(const SbatchJob& job) {
  const fs::path dir = fs::absolute(job.out) / "slurm";
  fs::create_directories(dir / "logs");
  const std::string cwd = fs::current_path().string();
  const std::string jobs = std::to_string(job.cpus);
  std::vector<std::string> shard = job.command, merge = job.command;
  const std::string head = "#!/bin/bash\n# written by hapsim --emit-sbatch (docs/cluster.md)\n";

  std::string array = head + "# one shard of " + std::to_string(job.tasks) +
                      " per array task; hapsim reads the shard from SLURM_ARRAY_TASK_*\n";
  array += "#SBATCH --job-name=" + job.name + "\n";
  array += "#SBATCH --array=0-" + std::to_string(job.tasks - 1) + "\n";
  array += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=" + jobs + "\n";
  array += "#SBATCH --output=" + (dir / "logs" / "shard-%a.out").string() + "\n";
  array += "set -euo pipefail\ncd " + shellQuote(cwd) + "\n";
  array +=
      "exec " + joined(shard) + " --jobs \"${SLURM_CPUS_PER_TASK:-" + jobs + "}\" --shard env\n";
  writeScript(dir / "array.sbatch", array);

  std::string m = head +
                  "# after every array task ended, whatever its exit code: rebuilds the "
                  "results from the run folders present and lists what is missing\n";
  m += "#SBATCH --job-name=" + job.name + "-merge\n";
  m += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=" + std::to_string(job.merge_cpus) + "\n";
  m += "#SBATCH --output=" + (dir / "logs" / "merge.out").string() + "\n";
  m += "set -euo pipefail\ncd " + shellQuote(cwd) + "\n";
  m += "exec " + joined(merge) + " --jobs \"${SLURM_CPUS_PER_TASK:-" +
       std::to_string(job.merge_cpus) + "}\" --merge\n";
  writeScript(dir / "merge.sbatch", m);

  std::string s =
      "#!/bin/bash\n# written by hapsim --emit-sbatch (docs/cluster.md): submits the "
      "array and its merge job; arguments (--partition, --time, --account, ...) go "
      "to both sbatch calls\nset -euo pipefail\nhere=" +
      shellQuote(dir.string()) + "\ncd " + shellQuote(cwd) + "\n";
  if (!job.before.empty()) s += joined(job.before) + "\n";
  s += "array=$(sbatch --parsable \"$@\" \"$here/array.sbatch\")\narray=${array%%;*}\n";
  s += "merge=$(sbatch --parsable \"$@\" --dependency=afterany:\"$array\" "
       "\"$here/merge.sbatch\")\nmerge=${merge%%;*}\n";
  s += "echo \"submitted array job $array (" + std::to_string(job.tasks) +
       " tasks) and merge job $merge after it; logs in $here/logs\"\n";
  writeScript(dir / "submit.sh", s);
  return dir / "submit.sh";
}

void reportMissing(const std::string& head, const std::vector<std::string>& ids,
                   const fs::path& file) {
  std::error_code ec;
  if (ids.empty()) {
    fs::remove(file, ec);
    return;
  }
  std::string all, shown;
  for (size_t i = 0; i < ids.size(); ++i) {
    all += ids[i] + "\n";
    if (i < kMissingShown) shown += " " + ids[i];
  }
  if (ids.size() > kMissingShown)
    shown += " ... and " + std::to_string(ids.size() - kMissingShown) + " more";
  writeFileAtomic(file.string(), all);
  std::fprintf(stderr, "%s%s (all in %s)\n", head.c_str(), shown.c_str(), file.string().c_str());
}

}  // namespace hapsim::cli
