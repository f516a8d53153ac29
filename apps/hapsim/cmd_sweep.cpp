// hapsim sweep: a grid of runs (scenarios x overrides x seeds), each a separate `hapsim run`
// process, a few at a time. Resumable: a run whose folder already has a complete result.json is
// not redone; one that is missing or broken is. The sweep folder is locked while a sweep writes it.
// --shard I/N runs every N-th run, so one sweep splits across machines (docs/cli.md).

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/hapsim/batch.h"
#include "apps/hapsim/commands.h"
#include "apps/hapsim/process.h"
#include "apps/hapsim/sweep_exec.h"
#include "core/input_error.h"
#include "core/outcome.h"
#include "core/process.h"
#include "render/run_folder.h"
#include "scenarios/atomic_file.h"
#include "scenarios/output_folder.h"
#include "scenarios/scenario.h"
#include "scenarios/sweep.h"

namespace hapsim::cli {

namespace fs = std::filesystem;

namespace {

// the sweep polls its runs this often (and redraws a terminal's progress line)
constexpr auto kPollInterval = std::chrono::milliseconds(200);

struct SweepOptions {
  std::string file;
  std::string out;  // default runs/sweep-<name>
  int jobs = 0;     // 0 = the number of cores
  std::string shard = "1/1";
  bool render = false;
  bool force = false;
  bool strict = false;
  bool merge = false;
  int emit_sbatch = 0;
  std::vector<std::string> set;
  std::vector<uint64_t> seeds;  // empty: the script's
};

// result.json of a finished run, or null when there is none or it cannot be read (an
// interrupted or corrupted run: the sweep runs it again); an outcome that is not a run outcome's
// name (core/outcome.h) is an InputError
nlohmann::json finishedResult(const fs::path& res) {
  if (!fs::exists(res)) return nullptr;
  try {
    nlohmann::json j = render::readJsonFile(res.string());
    if (j.is_object() && j.contains("outcome") && j["outcome"].is_string()) {
      parseRunOutcome(j["outcome"].get<std::string>(), res.string());
      return j;
    }
  } catch (const render::RunFolderError&) {
  }
  std::fprintf(stderr, "sweep: %s is not a complete result; that run is made again\n",
               res.string().c_str());
  return nullptr;
}

// Locks `dir` for this process (released when it exits): two sweeps writing one folder would
// start the same runs into the same run folders. A whole sweep (or a merge) holds .lock
// exclusively; a shard of N > 1 holds it shared and its own .lock.shard-I-of-N exclusively, so
// the shards of one sweep run side by side in one shared folder but never twice, nor beside a
// whole sweep.
void lockSweepFolder(const fs::path& dir, int shard_i, int shard_n) {
  const std::string what = "--out " + dir.string();
  if (shard_n == 1) return lockFile(dir / ".lock", false, false, what);
  lockFile(dir / ".lock", true, false, what);
  lockFile(dir / (".lock.shard-" + std::to_string(shard_i) + "-of-" + std::to_string(shard_n)),
           false, false,
           what + " (shard " + std::to_string(shard_i) + "/" + std::to_string(shard_n) + ")");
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

namespace {

// the script's runs with the command line's --set after each run's own
scenarios::SweepSpec withSet(scenarios::SweepSpec spec, const std::vector<std::string>& set) {
  std::vector<scenarios::Override> extra;
  for (const std::string& s : set) extra.push_back(scenarios::parseOverride(s));
  for (scenarios::SweepRun& r : spec.runs)
    r.overrides.insert(r.overrides.end(), extra.begin(), extra.end());
  return spec;
}

std::string oneLine(const std::string& lines) {
  std::string s;
  for (char c : lines) s += c == '\n' ? ' ' : c;
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s.empty() ? "(none)" : s;
}

// a folder's runs were all made with one --set: set.txt keeps it, and another one is refused
void checkFolderSet(const fs::path& out, const std::vector<std::string>& set, bool merge) {
  std::string want;
  for (const std::string& s : set) want += s + "\n";
  const fs::path file = out / "set.txt";
  std::string have;
  if (fs::exists(file)) {
    std::ifstream in(file);
    have.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const bool fresh = !fs::exists(out / "runs") || fs::is_empty(out / "runs");
  if (!fresh && have != want)
    throw InputError(file.string() + ": the runs in " + out.string() + " were made with --set " +
                     oneLine(have) + ", this command has --set " + oneLine(want) +
                     " (expected the same; use another --out)");
  if (merge) return;
  if (want.empty())
    fs::remove(file);
  else if (have != want)
    writeFileAtomic(file.string(), want);
}

}  // namespace

int executeSweep(const scenarios::SweepSpec& script, const SweepExecOptions& o) {
  const auto [shard_i, shard_n] = o.merge || o.emit_sbatch ? std::pair{1, 1} : parseShard(o.shard);
  const scenarios::SweepSpec spec = withSet(script, o.set);
  checkRuns(spec, spec.file);
  const fs::path out = o.out;
  if (o.merge && !fs::exists(out / ".hapsim"))
    throw InputError("--out " + out.string() + ": no " + o.what +
                     " folder there to merge (expected the folder the shards wrote, with its "
                     ".hapsim mark)");
  claimFolder(out.string(), o.force);
  if (o.emit_sbatch) {
    SbatchJob job;
    job.name = std::string("hapsim-") + o.what + "-" + spec.name;
    job.out = out;
    job.command = o.command;
    for (const std::string& s : o.set) job.command.insert(job.command.end(), {"--set", s});
    job.tasks = o.emit_sbatch;
    job.cpus = o.jobs > 0 ? o.jobs : 1;
    const fs::path submit = writeSbatch(job);
    std::printf("%s\n", submit.string().c_str());
    std::fprintf(stderr, "%s %s: %zu runs in %d shards; submit with: bash %s [sbatch options]\n",
                 o.what, spec.name.c_str(), spec.runs.size(), o.emit_sbatch,
                 submit.string().c_str());
    return kExitOk;
  }
  lockSweepFolder(out, shard_i, shard_n);
  checkFolderSet(out, o.set, o.merge);
  fs::create_directories(out / "runs");
  fs::create_directories(out / "logs");
  const std::string exe = selfExe();
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());

  std::vector<const scenarios::SweepRun*> todo;
  int mine = 0;
  for (size_t i = 0; i < spec.runs.size(); ++i) {
    if (static_cast<int>(i % shard_n) != shard_i - 1) continue;
    ++mine;
    if (!o.merge && finishedResult(out / "runs" / spec.runs[i].id / "result.json").is_null())
      todo.push_back(&spec.runs[i]);
  }
  if (o.merge)
    std::fprintf(stderr, "%s %s: merging the run folders in %s/ (%zu runs in the %s)\n", o.what,
                 spec.name.c_str(), out.string().c_str(), spec.runs.size(), o.what);
  else
    std::fprintf(stderr,
                 "%s %s: %zu runs, shard %d/%d has %d (%zu to run, %d already done), %d jobs -> "
                 "%s/\n",
                 o.what, spec.name.c_str(), spec.runs.size(), shard_i, shard_n, mine, todo.size(),
                 mine - static_cast<int>(todo.size()), jobs, out.string().c_str());

  std::map<pid_t, const scenarios::SweepRun*> active;
  size_t next = 0;
  int failures = 0;
  Progress progress(todo.size());
  while (next < todo.size() || !active.empty()) {
    while (next < todo.size() && static_cast<int>(active.size()) < jobs) {
      active[spawnRun(exe, *todo[next], out, o.render)] = todo[next];
      ++next;
    }
    int status = 0;
    pid_t pid = 0;
    while ((pid = waitpid(-1, &status, WNOHANG)) == 0) {
      progress.tick();
      std::this_thread::sleep_for(kPollInterval);
    }
    if (pid < 0) break;
    const scenarios::SweepRun* r = active[pid];
    active.erase(pid);
    const int code = exitStatus(status).shellCode();
    std::string outcome = "error (exit " + std::to_string(code) + ", see logs/" + r->id + ".log)";
    if (code < 2) {
      const nlohmann::json res = finishedResult(out / "runs" / r->id / "result.json");
      if (!res.is_null()) outcome = res["outcome"];
    }
    // a run that ended without a complete result.json crashed, whatever its exit code
    if (code >= 2 || outcome.rfind("error (", 0) == 0) ++failures;
    progress.step(r->id + ": " + outcome);
  }
  progress.finish();

  // results.jsonl and the summary cover every run of the sweep whose folder is here (all shards
  // that were copied together)
  std::string lines;
  std::vector<nlohmann::json> rows;
  std::map<std::string, std::map<std::string, int>> groups;  // group -> outcome -> count
  std::vector<std::string> order, missing;
  int present = 0, reached = 0;
  for (const scenarios::SweepRun& r : spec.runs) {
    const nlohmann::json res = finishedResult(out / "runs" / r.id / "result.json");
    if (res.is_null()) {
      missing.push_back(r.id);
      continue;
    }
    ++present;
    const nlohmann::json row = summaryRow(r, res);
    lines += row.dump() + "\n";
    rows.push_back(row);
    if (!groups.count(r.group)) order.push_back(r.group);
    const Outcome outcome = parseRunOutcome(res["outcome"].get<std::string>(), "result.json");
    ++groups[r.group][toString(outcome)];
    reached += outcome == Outcome::reached;
  }
  // shards of one sweep may finish together in a shared folder: one writes at a time
  ScopedLock writing(out / ".lock.results");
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
      if (k != toString(Outcome::reached) && k != toString(Outcome::tipped))
        other += k + ":" + std::to_string(c) + " ";
    }
    summary["groups"][g] = groups[g];
    std::printf("%-40s %5d %8d %7d %s\n", g.c_str(), n, groups[g][toString(Outcome::reached)],
                groups[g][toString(Outcome::tipped)], other.c_str());
  }
  std::printf("reached %d of %d completed runs (%zu in the sweep)\n", reached, present,
              spec.runs.size());
  writeFileAtomic((out / "summary.json").string(), summary.dump(2) + "\n");
  if (o.merge)
    reportMissing(o.what + std::string(" ") + spec.name + ": " + std::to_string(missing.size()) +
                      " of " + std::to_string(spec.runs.size()) + " runs missing:",
                  missing, out / "missing.txt");
  if (failures) return kExitInternal;
  if (o.merge && !missing.empty()) return kExitOutcome;
  if (o.strict) return reached == present && missing.empty() ? kExitOk : kExitOutcome;
  return kExitOk;
}

namespace {

int runSweep(const SweepOptions& o) {
  scenarios::SweepSpec spec = scenarios::loadSweep(o.file);
  if (!o.seeds.empty()) spec = scenarios::withSeeds(spec, o.seeds);
  SweepExecOptions e;
  e.out = o.out.empty() ? fs::path("runs") / ("sweep-" + spec.name) : fs::path(o.out);
  copyBatchOptions(o, e);
  e.command = {selfExe(), "sweep", o.file, "--out", e.out.string()};
  if (!o.seeds.empty()) {
    std::string list;
    for (uint64_t s : o.seeds) list += (list.empty() ? "" : ",") + std::to_string(s);
    e.command.insert(e.command.end(), {"--seeds", list});
  }
  if (o.render) e.command.push_back("--render");
  return executeSweep(spec, e);
}

}  // namespace

void addSweepCommand(CLI::App& parent, Runner& run) {
  auto o = std::make_shared<SweepOptions>();
  auto* cmd = parent.add_subcommand(
      "sweep", "A grid of runs (scenarios x parameters x seeds) in parallel processes; resumable");
  cmd->add_option("sweep", o->file, "Sweep script (.lua)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "Sweep folder (default runs/sweep-<name>)");
  cmd->add_option("--seeds", o->seeds,
                  "Seeds for every run in place of the script's, e.g. --seeds 4,5,6 (each group "
                  "of runs once per seed; the run ids say the seed)")
      ->delimiter(',');
  addBatchOptions(cmd, *o);
  cmd->callback([o, &run] { run = [o] { return runSweep(*o); }; });
}

}  // namespace hapsim::cli
