// hapsim sweep: a grid of runs (scenarios x overrides x seeds), each a separate `hapsim run`
// process, a few at a time. Resumable: a run whose folder already has a complete result.json is
// not redone; one that is missing or broken is. The sweep folder is locked while a sweep writes it.
// --shard I/N runs every N-th run, so one sweep splits across machines (docs/cli.md).

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "apps/hapsim/commands.h"
#include "apps/hapsim/process.h"
#include "apps/hapsim/sweep_exec.h"
#include "engine/input_error.h"
#include "render/run_folder.h"
#include "scenarios/atomic_file.h"
#include "scenarios/output_folder.h"
#include "scenarios/scenario.h"
#include "scenarios/sweep.h"

namespace hapsim::cli {

namespace fs = std::filesystem;

namespace {

struct SweepOptions {
  std::string file;
  std::string out;  // default runs/sweep-<name>
  int jobs = 0;     // 0 = the number of cores
  std::string shard = "1/1";
  bool render = false;
  bool force = false;
};

// result.json of a finished run, or null when there is none or it cannot be read (an
// interrupted or corrupted run: the sweep runs it again)
nlohmann::json finishedResult(const fs::path& res) {
  if (!fs::exists(res)) return nullptr;
  try {
    nlohmann::json j = render::readJsonFile(res.string());
    if (j.is_object() && j.contains("outcome") && j["outcome"].is_string()) return j;
  } catch (const render::RunFolderError&) {
  }
  std::fprintf(stderr, "sweep: %s is not a complete result; that run is made again\n",
               res.string().c_str());
  return nullptr;
}

// Holds `dir`/.lock for this process (released when it exits): two sweeps writing one folder
// would start the same runs into the same run folders.
void lockSweepFolder(const fs::path& dir) {
  const std::string path = (dir / ".lock").string();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError("--out " + dir.string() + ": cannot create .lock: " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {0};
    const ssize_t n = ::pread(fd, pid, sizeof pid - 1, 0);
    ::close(fd);
    throw InputError("--out " + dir.string() + ": another hapsim sweep (pid " +
                     (n > 0 ? std::string(pid, static_cast<size_t>(n)) : "?") +
                     ") is writing this folder; wait for it or stop it first");
  }
  const std::string me = std::to_string(::getpid());
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, me.data(), me.size(), 0) < 0) {
    // the pid is only for the message of a second sweep; the lock itself holds
  }
  // fd stays open (and the lock held) until the process ends
}

// Every run's `set` against its scenario's schema, before any run starts: a typo is one line
// here, not a crashed run per seed.
void checkRuns(const scenarios::SweepSpec& spec, const std::string& file) {
  std::set<std::pair<std::string, std::string>> seen;
  for (const scenarios::SweepRun& r : spec.runs) {
    std::string key;
    for (const auto& o : r.overrides) key += o.path + "=" + o.value + "\n";
    if (!seen.insert({r.scenario, key}).second) continue;
    try {
      scenarios::loadScenarioSpec(r.scenario, r.overrides);
    } catch (const InputError& e) {
      throw InputError(file + ": run " + r.id + ": " + e.what());
    }
  }
}

// "I/N" with 1 <= I <= N
std::pair<int, int> parseShard(const std::string& s) {
  int i = 0, n = 0;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%d/%d%c", &i, &n, &tail) != 2 || n < 1 || i < 1 || i > n)
    throw InputError("--shard " + s + ": expected I/N with 1 <= I <= N (e.g. 2/4)");
  return {i, n};
}

// starts `hapsim run` for one run; its output goes to <out>/logs/<id>.log
pid_t spawnRun(const std::string& exe, const scenarios::SweepRun& r, const fs::path& out,
               bool render) {
  std::vector<std::string> args = {exe,
                                   "run",
                                   r.scenario,
                                   "--out",
                                   (out / "runs" / r.id).string(),
                                   "--seed",
                                   std::to_string(r.seed),
                                   "--quiet"};
  if (!render) args.push_back("--no-render");
  for (const auto& o : r.overrides) args.insert(args.end(), {"--set", o.path + "=" + o.value});
  return spawnLogged(args, (out / "logs" / (r.id + ".log")).string());
}

// the result.json fields results.jsonl and results.csv carry, in column order
constexpr const char* kRowKeys[] = {"planner",
                                    "ground_truth",
                                    "outcome",
                                    "sim_time_s",
                                    "wall_time_s",
                                    "rtf",
                                    "path_length_m",
                                    "oracle_length_m",
                                    "path_ratio",
                                    "spl",
                                    "time_to_goal_s",
                                    "tip_overs",
                                    "max_roll_deg",
                                    "max_pitch_deg",
                                    "max_abs_ltr",
                                    "subgoals",
                                    "hazards",
                                    "tree_nodes_peak",
                                    "tree_nodes_created",
                                    "planner_bytes_peak",
                                    "planner_tick_ms_p50",
                                    "planner_tick_ms_p99",
                                    "planner_cpu_ms_p50",
                                    "planner_cpu_ms_p99",
                                    "trajectory_hash"};

nlohmann::json summaryRow(const scenarios::SweepRun& r, const nlohmann::json& res) {
  nlohmann::json set = nlohmann::json::object();
  for (const auto& o : r.overrides) set[o.path] = o.value;
  nlohmann::json row = {
      {"id", r.id}, {"group", r.group}, {"scenario", r.scenario}, {"seed", r.seed}, {"set", set}};
  for (const char* k : kRowKeys)
    if (res.contains(k)) row[k] = res[k];
  return row;
}

// CSV field: quoted when it holds a comma, a quote or a newline
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  q += '"';
  return q;
}

std::string csvValue(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return csvField(v.get<std::string>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_object()) {  // `set`: key=value;key=value
    std::string s;
    // appended piece by piece: gcc 12 warns falsely on "lit" + std::string&&
    for (const auto& [k, x] : v.items()) {
      if (!s.empty()) s += ';';
      s += k;
      s += '=';
      s += x.is_string() ? x.get<std::string>() : x.dump();
    }
    return csvField(s);
  }
  return v.dump();
}

// results.csv: one row per run, the columns of results.jsonl flattened (for pandas)
std::string resultsCsv(const std::vector<nlohmann::json>& rows) {
  std::vector<std::string> cols = {"id", "group", "scenario", "seed", "set"};
  for (const char* k : kRowKeys) cols.emplace_back(k);
  std::string out;
  for (size_t i = 0; i < cols.size(); ++i) {
    if (i) out += ',';
    out += cols[i];
  }
  out += '\n';
  for (const nlohmann::json& r : rows) {
    for (size_t i = 0; i < cols.size(); ++i) {
      if (i) out += ',';
      if (r.contains(cols[i])) out += csvValue(r[cols[i]]);
    }
    out += '\n';
  }
  return out;
}

}  // namespace

nlohmann::json finishedRunResult(const fs::path& res) { return finishedResult(res); }

int executeSweep(const scenarios::SweepSpec& spec, const SweepExecOptions& o) {
  const auto [shard_i, shard_n] = parseShard(o.shard);
  checkRuns(spec, spec.file);
  const fs::path out = o.out;
  claimFolder(out.string(), o.force);
  lockSweepFolder(out);
  fs::create_directories(out / "runs");
  fs::create_directories(out / "logs");
  const std::string exe = selfExe();
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());

  std::vector<const scenarios::SweepRun*> todo;
  int mine = 0;
  for (size_t i = 0; i < spec.runs.size(); ++i) {
    if (static_cast<int>(i % shard_n) != shard_i - 1) continue;
    ++mine;
    if (finishedResult(out / "runs" / spec.runs[i].id / "result.json").is_null())
      todo.push_back(&spec.runs[i]);
  }
  std::fprintf(
      stderr, "%s %s: %zu runs, shard %d/%d has %d (%zu to run, %d already done), %d jobs -> %s/\n",
      o.what, spec.name.c_str(), spec.runs.size(), shard_i, shard_n, mine, todo.size(),
      mine - static_cast<int>(todo.size()), jobs, out.string().c_str());

  std::map<pid_t, const scenarios::SweepRun*> active;
  size_t next = 0, finished = 0;
  int failures = 0;
  while (next < todo.size() || !active.empty()) {
    while (next < todo.size() && static_cast<int>(active.size()) < jobs) {
      active[spawnRun(exe, *todo[next], out, o.render)] = todo[next];
      ++next;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    const scenarios::SweepRun* r = active[pid];
    active.erase(pid);
    ++finished;
    const int code = exitCodeOf(status);
    std::string outcome =
        code >= 2 ? "error (exit " + std::to_string(code) + ", see logs/" + r->id + ".log)" : "?";
    if (code < 2) {
      const nlohmann::json res = finishedResult(out / "runs" / r->id / "result.json");
      if (!res.is_null()) outcome = res["outcome"];
    }
    if (code >= 2) ++failures;
    std::fprintf(stderr, "[%zu/%zu] %s: %s\n", finished, todo.size(), r->id.c_str(),
                 outcome.c_str());
  }

  // results.jsonl and the summary cover every run of the sweep whose folder is here (all shards
  // that were copied together)
  std::string lines;
  std::vector<nlohmann::json> rows;
  std::map<std::string, std::map<std::string, int>> groups;  // group -> outcome -> count
  std::vector<std::string> order;
  int present = 0, reached = 0;
  for (const scenarios::SweepRun& r : spec.runs) {
    const nlohmann::json res = finishedResult(out / "runs" / r.id / "result.json");
    if (res.is_null()) continue;
    ++present;
    const nlohmann::json row = summaryRow(r, res);
    lines += row.dump() + "\n";
    rows.push_back(row);
    if (!groups.count(r.group)) order.push_back(r.group);
    const std::string outcome = row.value("outcome", "?");
    ++groups[r.group][outcome];
    reached += outcome == "reached";
  }
  writeFileAtomic((out / "results.jsonl").string(), lines);
  writeFileAtomic((out / "results.csv").string(), resultsCsv(rows));
  nlohmann::json summary = {{"sweep", spec.name},
                            {"runs", spec.runs.size()},
                            {"completed", present},
                            {"reached", reached},
                            {"groups", nlohmann::json::object()}};
  std::printf("%-40s %5s %8s %7s %s\n", "group", "runs", "reached", "tipped", "other");
  for (const std::string& g : order) {
    int n = 0;
    std::string other;
    for (const auto& [k, c] : groups[g]) {
      n += c;
      if (k != "reached" && k != "tipped") other += k + ":" + std::to_string(c) + " ";
    }
    summary["groups"][g] = groups[g];
    std::printf("%-40s %5d %8d %7d %s\n", g.c_str(), n, groups[g]["reached"], groups[g]["tipped"],
                other.c_str());
  }
  std::printf("reached %d of %d completed runs (%zu in the sweep)\n", reached, present,
              spec.runs.size());
  writeFileAtomic((out / "summary.json").string(), summary.dump(2) + "\n");
  if (failures) return kExitInternal;
  return reached == present && present == static_cast<int>(spec.runs.size()) ? kExitOk
                                                                             : kExitOutcome;
}

namespace {

int runSweep(const SweepOptions& o) {
  const scenarios::SweepSpec spec = scenarios::loadSweep(o.file);
  SweepExecOptions e;
  e.out = o.out.empty() ? fs::path("runs") / ("sweep-" + spec.name) : fs::path(o.out);
  e.jobs = o.jobs;
  e.shard = o.shard;
  e.render = o.render;
  e.force = o.force;
  return executeSweep(spec, e);
}

}  // namespace

void addSweepCommand(CLI::App& parent, Runner& run) {
  auto o = std::make_shared<SweepOptions>();
  auto* cmd = parent.add_subcommand(
      "sweep", "A grid of runs (scenarios x parameters x seeds) in parallel processes; resumable");
  cmd->add_option("sweep", o->file, "Sweep script (.lua)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "Sweep folder (default runs/sweep-<name>)");
  addBatchOptions(cmd, *o);
  cmd->callback([o, &run] { run = [o] { return runSweep(*o); }; });
}

}  // namespace hapsim::cli
