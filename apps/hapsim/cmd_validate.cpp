// hapsim validate: α/β validation against simulated tip-over (docs/validate.md).
//
// The parent draws the stratified edge sample once (plan.json), then runs `--jobs` worker
// processes (this binary with --worker I/N), each trying every N-th chunk of edges and writing
// parts/chunk-NNNNN.json when a chunk is done. A rerun skips finished chunks (resumable) and a
// chunk's answer does not depend on which process ran it (deterministic). The parent then
// merges the chunks, runs the rigs, summarizes, runs the closed-loop scenarios at the
// recommendation and writes edges.csv, validation.json and validation.html.

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "apps/hapsim/batch.h"
#include "apps/hapsim/commands.h"
#include "apps/hapsim/process.h"
#include "core/input_error.h"
#include "core/outcome.h"
#include "core/process.h"
#include "core/units.h"
#include "render/validation_report.h"
#include "scenarios/atomic_file.h"
#include "scenarios/validation/codec.h"
#include "scenarios/validation/edge_plan.h"
#include "scenarios/validation/spec.h"
#include "scenarios/validation/summary.h"
#include "scenarios/validation/terrain.h"
#include "scenarios/validation/trial.h"

namespace hapsim::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// edges per chunk: the unit of resume and of the split between workers (~2 s of the default
// script each; small, so even a tiny validation spreads over several workers)
constexpr int kChunkEdges = 4;
// the parent reports progress at most this often (s): in a log, and on a terminal
constexpr double kProgressEveryS = 15.0;
constexpr double kProgressTtyEveryS = 1.0;
// the parent polls its workers this often
constexpr auto kPollInterval = std::chrono::milliseconds(200);

struct ValidateOptions {
  std::string file;
  std::string out;            // default runs/validate-<name>
  int jobs = 0;               // 0 = the number of cores
  std::string worker;         // internal: "I/N"
  std::string shard = "1/1";  // I/N or env: chunks I, I+N, ... only, no merge (N > 1)
  bool json = false;
  bool strict = false;     // exit 1 without a recommendation or after a closed-loop tip-over
  bool merge = false;      // run no edge trial: merge the chunks present, or list the missing
  bool plan_only = false;  // write plan.json and stop
  int emit_sbatch = 0;     // > 0: write Slurm scripts for this many shards, run nothing
};

std::pair<int, int> parseWorker(const std::string& s) {
  int i = 0, n = 0;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%d/%d%c", &i, &n, &tail) != 2 || n < 1 || i < 1 || i > n)
    throw InputError("--worker " + s + ": expected I/N with 1 <= I <= N");
  return {i, n};
}

std::string chunkPath(const fs::path& out, int c) {
  char name[32];
  std::snprintf(name, sizeof name, "chunk-%05d.json", c);
  return (out / "parts" / name).string();
}

json readJson(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error(p.string() + ": cannot read");
  return json::parse(in);
}

std::string fmt17(double v) {
  char s[40];
  std::snprintf(s, sizeof s, "%.17g", v);
  return s;
}

int chunkCount(const scenarios::EdgePlan& plan) {
  return static_cast<int>((plan.edges.size() + kChunkEdges - 1) / kChunkEdges);
}

// --- worker ------------------------------------------------------------------------------------

// the chunks of shard I/N: I-1, I-1+N, ...
std::vector<int> shardChunks(const scenarios::EdgePlan& plan, int si, int sn) {
  std::vector<int> v;
  for (int c = si - 1; c < chunkCount(plan); c += sn) v.push_back(c);
  return v;
}

// worker wi of wn takes every wn-th chunk of shard si/sn
int runWorker(const scenarios::ValidateSpec& spec, const scenarios::EdgePlan& plan,
              const fs::path& out, int si, int sn, int wi, int wn) {
  std::optional<std::pair<int, scenarios::ValidationTerrain>> terrain;
  const std::vector<int> mine = shardChunks(plan, si, sn);
  for (size_t m = static_cast<size_t>(wi - 1); m < mine.size(); m += static_cast<size_t>(wn)) {
    const int c = mine[m];
    if (fs::exists(chunkPath(out, c))) continue;
    const auto t0 = std::chrono::steady_clock::now();
    json trials = json::array();
    const size_t lo = static_cast<size_t>(c) * kChunkEdges;
    const size_t hi = std::min(plan.edges.size(), lo + kChunkEdges);
    for (size_t k = lo; k < hi; ++k) {
      const scenarios::PlannedEdge& e = plan.edges[k];
      if (!terrain || terrain->first != e.terrain) {
        terrain.reset();  // one terrain at a time: the plan groups edges by terrain
        terrain.emplace(e.terrain,
                        scenarios::buildValidationTerrain(spec, static_cast<size_t>(e.terrain)));
      }
      for (int v = 0; v < static_cast<int>(spec.vehicles.size()); ++v)
        trials.push_back(scenarios::toJson(scenarios::runEdgeTrial(spec, terrain->second, e, v)));
    }
    writeFileAtomic(chunkPath(out, c), trials.dump() + "\n");
    std::fprintf(stderr, "chunk %d (edges %zu-%zu): %.1f s\n", c, lo, hi - 1,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return kExitOk;
}

// --- closed loop -------------------------------------------------------------------------------

json closedLoop(const scenarios::ValidateSpec& spec, const json& rec, const fs::path& out,
                int jobs) {
  const double alpha = rec["slope_max"].get<double>(), beta = rec["slope_sum_max"].get<double>();
  const double deg = std::atan(alpha) * kRadToDeg;
  const std::string exe = selfExe();
  fs::create_directories(out / "closed_loop");
  std::vector<std::pair<std::string, fs::path>> todo;  // scenario, run folder
  std::vector<std::pair<std::string, fs::path>> all;
  for (const std::string& sc : spec.closed_loop) {
    const fs::path dir = out / "closed_loop" / fs::path(sc).stem();
    all.push_back({sc, dir});
    // a finished run at these thresholds is kept
    const fs::path res = dir / "result.json";
    if (fs::exists(res)) {
      const json r = readJson(res);
      const json& p = r["params"]["planner"];
      if (std::fabs(p.value("slope_max", -1.0) - alpha) <= 1e-9 * alpha &&
          p.value("slope_sum_max", -1.0) == beta)
        continue;
    }
    fs::remove_all(dir);
    todo.push_back({sc, dir});
  }
  std::map<pid_t, size_t> active;
  size_t next = 0;
  bool failed = false;
  while (next < todo.size() || !active.empty()) {
    while (next < todo.size() && static_cast<int>(active.size()) < jobs) {
      const auto& [sc, dir] = todo[next];
      fs::create_directories(out / "logs");
      const std::vector<std::string> args = {exe,
                                             "run",
                                             sc,
                                             "--out",
                                             dir.string(),
                                             "--no-render",
                                             "--quiet",
                                             "--set",
                                             "planner.slope_max_deg=" + fmt17(deg),
                                             "--set",
                                             "planner.slope_sum_max=" + fmt17(beta)};
      active[spawnLogged(
          args, (out / "logs" / ("closed_loop_" + dir.filename().string() + ".log")).string())] =
          next;
      std::fprintf(stderr, "closed loop: %s at slope_max_deg %.3f, slope_sum_max %g\n",
                   fs::path(sc).filename().string().c_str(), deg, beta);
      ++next;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    const size_t i = active[pid];
    active.erase(pid);
    if (exitStatus(status).shellCode() >= kExitBadInput) {
      std::fprintf(stderr, "closed loop: %s failed (exit %d, see logs/closed_loop_%s.log)\n",
                   todo[i].first.c_str(), exitStatus(status).shellCode(),
                   todo[i].second.filename().string().c_str());
      failed = true;
    }
  }
  if (failed) throw std::runtime_error("a closed-loop run did not finish");
  json runs = json::array();
  int tipped = 0, reached = 0;
  for (const auto& [sc, dir] : all) {
    const json r = readJson(dir / "result.json");
    json row = {{"scenario", fs::path(sc).stem().string()}, {"file", sc}};
    for (const char* k : {"outcome", "outcome_reason", "sim_time_s", "path_length_m",
                          "max_roll_deg", "max_pitch_deg", "max_abs_ltr", "trajectory_hash"})
      if (r.contains(k)) row[k] = r[k];
    const Outcome outcome = parseRunOutcome(r.value("outcome", ""), (dir / "result.json").string());
    tipped += outcome == Outcome::tipped;
    reached += outcome == Outcome::reached;
    runs.push_back(row);
  }
  return {{"vehicle", "the scenarios' own"},
          {"slope_max", alpha},
          {"slope_max_deg", deg},
          {"slope_sum_max", beta},
          {"runs", runs},
          {"reached", reached},
          {"tipped", tipped}};
}

// --- parent ------------------------------------------------------------------------------------

scenarios::EdgePlan makeOrLoadPlan(const scenarios::ValidateSpec& spec, const fs::path& out) {
  const fs::path file = out / "plan.json";
  // shards started together in one shared folder: one draws the plan, the others read it
  ScopedLock planning(out / ".lock.plan");
  if (!fs::exists(file)) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<scenarios::ValidationTerrain> built;
    std::vector<const scenarios::ValidationTerrain*> ptrs;
    for (size_t i = 0; i < spec.terrains.size(); ++i)
      built.push_back(scenarios::buildValidationTerrain(spec, i));
    for (const auto& t : built) ptrs.push_back(&t);
    const scenarios::EdgePlan plan = scenarios::planEdges(spec, ptrs);
    writeFileAtomic(file.string(), scenarios::toJson(plan, spec).dump() + "\n");
    std::fprintf(stderr, "plan: %zu edges from %lld candidate start points (%.1f s)\n",
                 plan.edges.size(), plan.candidates_drawn,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const json j = readJson(file);
  if (j.value("script_hash", "") != spec.hash())
    throw InputError(file.string() + ": script_hash " + j.value("script_hash", "?") +
                     " belongs to another script or seed (expected " + spec.hash() + " for " +
                     spec.file + "; use another --out or remove the folder)");
  return scenarios::edgePlanFromJson(j);
}

// runs workers for the chunks of shard si/sn not done yet; returns an exit code
int runWorkers(const ValidateOptions& o, const scenarios::EdgePlan& plan, const fs::path& out,
               int jobs, int si, int sn) {
  const std::vector<int> chunks = shardChunks(plan, si, sn);
  auto countDone = [&] {
    int done = 0;
    for (int c : chunks) done += fs::exists(chunkPath(out, c));
    return done;
  };
  const int missing = static_cast<int>(chunks.size()) - countDone();
  if (sn > 1)
    std::fprintf(stderr, "edges: %zu in %d chunks, shard %d/%d has %zu, %d to run, %d jobs\n",
                 plan.edges.size(), chunkCount(plan), si, sn, chunks.size(), missing,
                 std::min(jobs, std::max(missing, 1)));
  else
    std::fprintf(stderr, "edges: %zu in %d chunks, %d to run, %d jobs\n", plan.edges.size(),
                 chunkCount(plan), missing, std::min(jobs, std::max(missing, 1)));
  if (missing == 0) return kExitOk;
  const int n = std::min(jobs, missing);
  const std::string exe = selfExe();
  const std::string shard = std::to_string(si) + "/" + std::to_string(sn);
  std::map<pid_t, int> active;
  for (int i = 1; i <= n; ++i) {
    const std::string w = std::to_string(i) + "/" + std::to_string(n);
    active[spawnLogged(
        {exe, "validate", o.file, "--out", out.string(), "--shard", shard, "--worker", w},
        (out / "logs" / ("worker-" + std::to_string(i) + ".log")).string())] = i;
  }
  int worst = kExitOk;
  auto last = std::chrono::steady_clock::now();
  const auto t0 = last;
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  const int done0 = static_cast<int>(chunks.size()) - missing;
  Progress progress(static_cast<size_t>(missing));
  while (!active.empty()) {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      const int code = exitStatus(status).shellCode();
      if (code != kExitOk) {
        std::fprintf(stderr, "worker %d failed (exit %d, see %s/logs/worker-%d.log)\n", active[pid],
                     code, out.string().c_str(), active[pid]);
        worst = std::max(worst, code == kExitBadInput ? kExitBadInput : kExitInternal);
      }
      active.erase(pid);
      continue;
    }
    if (pid < 0) break;
    std::this_thread::sleep_for(kPollInterval);
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last).count() >=
        (tty ? kProgressTtyEveryS : kProgressEveryS)) {
      last = now;
      const int done = countDone();
      if (tty)
        progress.set(static_cast<size_t>(done - done0));
      else
        std::fprintf(stderr, "chunks done: %d/%zu (%.0f s)\n", done, chunks.size(),
                     std::chrono::duration<double>(now - t0).count());
    }
  }
  progress.set(static_cast<size_t>(countDone() - done0));
  progress.finish();
  return worst;
}

json terrainsJson(const scenarios::ValidateSpec& spec, const scenarios::EdgePlan& plan) {
  json out = json::array();
  for (size_t i = 0; i < spec.terrains.size(); ++i) {
    const auto& t = spec.terrains[i];
    int n = 0;
    for (const auto& e : plan.edges) n += e.terrain == static_cast<int>(i);
    out.push_back(
        {{"name", t.name},
         {"source", t.terrain.generate ? "generated:" + t.terrain.generate->kind : t.terrain.file},
         {"z_scale", t.z_scale},
         {"friction", t.terrain.friction},
         {"edges", n}});
  }
  return out;
}

json strataJson(const scenarios::ValidateSpec& spec, const scenarios::EdgePlan& plan) {
  const size_t ns = spec.slope_bins_deg.size() - 1, nr = spec.roughness_bins.size() - 1;
  std::vector<std::vector<int>> edges(ns, std::vector<int>(nr, 0)), cands = edges;
  for (const auto& e : plan.edges)
    ++edges[static_cast<size_t>(e.slope_bin)][static_cast<size_t>(e.roughness_bin)];
  for (size_t i = 0; i < plan.stratum_candidates.size(); ++i)
    cands[i / nr][i % nr] = plan.stratum_candidates[i];
  return {{"slope_bins_deg", spec.slope_bins_deg},
          {"roughness_bins_m", spec.roughness_bins},
          {"edges", edges},
          {"candidates", cands}};
}

int runValidate(const ValidateOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  const scenarios::ValidateSpec spec = scenarios::loadValidateSpec(o.file);
  const fs::path out =
      o.out.empty() ? fs::path("runs") / ("validate-" + spec.name) : fs::path(o.out);
  if (!o.worker.empty()) {
    const auto [wi, wn] = parseWorker(o.worker);
    const auto [si, sn] = parseShard(o.shard);
    const json j = readJson(out / "plan.json");
    if (j.value("script_hash", "") != spec.hash())
      throw InputError((out / "plan.json").string() + ": belongs to another script or seed");
    return runWorker(spec, scenarios::edgePlanFromJson(j), out, si, sn, wi, wn);
  }
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  if (o.emit_sbatch) {
    fs::create_directories(out);
    SbatchJob job;
    job.name = "hapsim-validate-" + spec.name;
    job.out = out;
    job.command = {selfExe(), "validate", o.file, "--out", out.string()};
    job.before = job.command;
    job.before.push_back("--plan-only");
    job.tasks = o.emit_sbatch;
    job.cpus = o.jobs > 0 ? o.jobs : 1;
    job.merge_cpus = job.cpus;  // the merge runs the closed-loop scenarios
    const fs::path submit = writeSbatch(job);
    std::printf("%s\n", submit.string().c_str());
    std::fprintf(stderr, "validate %s: %d shards; submit with: bash %s [sbatch options]\n",
                 spec.name.c_str(), o.emit_sbatch, submit.string().c_str());
    return kExitOk;
  }
  const auto [si, sn] = o.merge ? std::pair{1, 1} : parseShard(o.shard);
  if (o.merge && !fs::exists(out / "plan.json"))
    throw InputError("--out " + out.string() +
                     ": no plan.json to merge (expected the folder the shards wrote; "
                     "--plan-only makes the plan)");
  fs::create_directories(out / "parts");
  fs::create_directories(out / "logs");
  std::fprintf(stderr,
               "validate %s: %d edges x %zu vehicle(s) x %zu speed(s), %zu terrains -> %s/\n",
               spec.name.c_str(), spec.count, spec.vehicles.size(), spec.speeds.size(),
               spec.terrains.size(), out.string().c_str());
  const scenarios::EdgePlan plan = makeOrLoadPlan(spec, out);
  if (plan.edges.empty())
    throw InputError(spec.file +
                     ": no edge fits the terrains (expected room for the edge and its "
                     "sensing poses inside edges.margin, and strata that some edge "
                     "falls in)");
  if (o.plan_only) {
    std::fprintf(stderr, "plan: %zu edges in %d chunks -> %s\n", plan.edges.size(),
                 chunkCount(plan), (out / "plan.json").string().c_str());
    return kExitOk;
  }
  if (sn > 1) {  // a shard: its chunks only; the merge (--merge) does the rest
    const int code = runWorkers(o, plan, out, jobs, si, sn);
    if (code == kExitOk)
      std::fprintf(stderr, "shard %d/%d done; merge the shards with --merge\n", si, sn);
    return code;
  }
  if (o.merge) {
    std::vector<std::string> missing;
    for (int c = 0; c < chunkCount(plan); ++c)
      if (!fs::exists(chunkPath(out, c))) missing.push_back(fs::path(chunkPath(out, c)).stem());
    reportMissing("validate " + spec.name + ": " + std::to_string(missing.size()) + " of " +
                      std::to_string(chunkCount(plan)) + " chunks missing:",
                  missing, out / "missing.txt");
    if (!missing.empty()) return kExitOutcome;
  }
  // the rigs (a few seconds per vehicle) run beside the workers
  auto rigs_job = std::async(std::launch::async, [&spec] {
    std::vector<json> r;
    for (int v = 0; v < static_cast<int>(spec.vehicles.size()); ++v)
      r.push_back(scenarios::rigsJson(spec, v));
    return r;
  });
  if (!o.merge)
    if (const int code = runWorkers(o, plan, out, jobs, 1, 1); code != kExitOk) return code;
  const std::vector<json> rig = rigs_job.get();

  // merge, in edge order
  std::vector<scenarios::EdgeTrial> trials;
  for (int c = 0; c < chunkCount(plan); ++c) {
    const std::string chunk = chunkPath(out, c);
    for (const json& t : readJson(chunk)) {
      try {
        trials.push_back(scenarios::edgeTrialFromJson(t));
      } catch (const InputError& e) {
        throw InputError(chunk + ": " + e.what());
      }
    }
  }
  if (trials.size() != plan.edges.size() * spec.vehicles.size())
    throw std::runtime_error("the chunks hold " + std::to_string(trials.size()) +
                             " trials, expected " +
                             std::to_string(plan.edges.size() * spec.vehicles.size()));
  json vehicles = json::array();
  for (int v = 0; v < static_cast<int>(spec.vehicles.size()); ++v)
    vehicles.push_back(scenarios::summarize(spec, trials, v, rig[static_cast<size_t>(v)]));

  json closed = nullptr;
  const json& rec0 = vehicles[0]["recommended"];
  if (!spec.closed_loop.empty() && rec0.value("found", false))
    closed = closedLoop(spec, rec0, out, jobs);

  json result = {
      {"name", spec.name},
      {"script", spec.file},
      {"script_hash", spec.hash()},
      {"seed", spec.seed},
      {"edges", plan.edges.size()},
      {"edge_length_m", spec.length},
      {"headings", spec.headings},
      {"speeds", spec.speeds},
      {"sense_distances_m", spec.senseDistances()},
      {"candidates_drawn", plan.candidates_drawn},
      {"terrains", terrainsJson(spec, plan)},
      {"strata", strataJson(spec, plan)},
      {"method",
       {{"intervals", "Clopper-Pearson exact, two-sided 95%"},
        {"false_accept_rate",
         "failed / accepted: an accepted edge the vehicle did not traverse "
         "(tipped, fell_off, stuck or physics_error at any speed)"},
        {"false_reject_rate",
         "rejected / traversable: an edge traversed at every speed that the "
         "check rejected"},
        {"recommended",
         "among the grid cells whose accepted edges (sensed map) include no failure, whose "
         "one-sided Clopper-Pearson upper bound at `confidence` is at most max_false_accept and "
         "whose slope_max lies below the rigs' limit_deg: the one accepting the most edges, ties "
         "to the larger slope_max, then the larger slope_sum_max; `frontier` lists the largest "
         "such slope_max per slope_sum_max"}}},
      {"grid", vehicles[0]["grid"]},
      {"recommended", vehicles[0]["recommended"]},
      {"rigs", vehicles[0]["rigs"]},
      {"vehicles", vehicles},
      {"closed_loop", closed},
  };
  writeFileAtomic((out / "edges.csv").string(), scenarios::edgesCsv(spec, plan, trials));
  writeFileAtomic((out / "validation.json").string(), result.dump(2) + "\n");
  const std::string page = render::writeValidationReport(out.string());

  // the summary (to stderr when stdout carries the JSON)
  FILE* so = o.json ? stderr : stdout;
  bool ok = closed.is_null() || closed["tipped"].get<int>() == 0;
  for (const json& v : vehicles) {
    const json& r = v["recommended"];
    const json& rigs = v["rigs"];
    if (!r["found"].get<bool>()) {
      ok = false;
      std::fprintf(
          so, "vehicle %s: no recommendation (no grid cell with 0 failures and a bound <= %g)\n",
          v["vehicle"].get<std::string>().c_str(), spec.max_false_accept);
    } else {
      std::fprintf(
          so,
          "vehicle %s: recommended slope_max %.2f deg (%.4f), slope_sum_max %g: %ld accepted "
          "edges, %ld failures (one-sided %.0f%% bound %.2f%%)\n",
          v["vehicle"].get<std::string>().c_str(), r["slope_max_deg"].get<double>(),
          r["slope_max"].get<double>(), r["slope_sum_max"].get<double>(),
          r["accepted_edges"].get<long>(), r["failures"].get<long>(), 100 * spec.confidence,
          100 * r["false_accept_upper"].get<double>());
    }
    if (!rigs.value("skipped", false))
      std::fprintf(
          so,
          "  rigs: tip %.2f deg, pitch-over %.2f deg, climb %.2f deg, atan(mu %.2f) %.2f deg -> "
          "limit %.2f deg\n",
          rigs["tip_deg"].get<double>(), rigs["pitch_over_deg"].get<double>(),
          rigs["climb_deg"].get<double>(), rigs["mu"].get<double>(),
          rigs["traction_deg"].get<double>(), rigs["limit_deg"].get<double>());
    const json& grid = v["grid"];
    const json& top = grid["cells"][grid["cells"].size() - 1];
    std::fprintf(
        so,
        "  at the grid's top (slope_max %.1f deg, slope_sum_max %g): %ld false accepts of %ld "
        "accepted (sensed map), %ld of %ld (true terrain)\n",
        top["slope_max_deg"].get<double>(), top["slope_sum_max"].get<double>(),
        top["sensed"]["failures"].get<long>(), top["sensed"]["accepted"].get<long>(),
        top["true"]["failures"].get<long>(), top["true"]["accepted"].get<long>());
  }
  if (!closed.is_null()) {
    std::fprintf(so, "closed loop:");
    for (const json& r : closed["runs"])
      std::fprintf(so, " %s %s;", r["scenario"].get<std::string>().c_str(),
                   r.value("outcome", "?").c_str());
    std::fprintf(so, " %d tip-overs\n", closed["tipped"].get<int>());
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::fprintf(stderr, "wrote %s, %s/validation.json, %s/edges.csv (wall %.1f s)\n", page.c_str(),
               out.string().c_str(), out.string().c_str(), wall);
  if (o.json) {
    json brief = {{"out", out.string()}, {"wall_time_s", wall}, {"closed_loop", closed}};
    for (const json& v : vehicles) brief["recommended"].push_back(v["recommended"]);
    std::cout << brief.dump(2) << "\n";
  }
  return ok || !o.strict ? kExitOk : kExitOutcome;
}

}  // namespace

void addValidateCommand(CLI::App& parent, Runner& run) {
  auto o = std::make_shared<ValidateOptions>();
  auto* cmd = parent.add_subcommand(
      "validate",
      "α/β validation: the planner's feasibility check against the simulated vehicle on sampled "
      "edges (parallel, resumable), with rates, a recommendation and a report");
  cmd->add_option("validate", o->file, "Validation script (.lua)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "Output folder (default runs/validate-<name>)");
  cmd->add_option("--jobs", o->jobs, "Worker processes (default: the number of cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--json", o->json, "Print the recommendation as one JSON object");
  cmd->add_option("--shard", o->shard,
                  "Run only the chunks of shard I of N (1-based), e.g. 2/4, and no merge; env: "
                  "from the scheduler's variables (docs/cluster.md)")
      ->capture_default_str();
  cmd->add_flag("--plan-only", o->plan_only, "Draw the edge sample (plan.json) and stop");
  cmd->add_flag("--merge", o->merge,
                "Run no edge trial: merge the chunks present into validation.json (with the rigs "
                "and the closed-loop runs), or list the missing ones (exit 1)");
  cmd->add_flag("--strict", o->strict,
                "Exit 1 when a vehicle has no recommendation or a closed-loop run tipped "
                "(default: 0 once the validation completed)");
  cmd->add_option("--emit-sbatch", o->emit_sbatch,
                  "Write a Slurm array script of N shards, a merge job (afterany) and submit.sh "
                  "into <out>/slurm/, and run nothing")
      ->check(CLI::Range(1, 100000));
  cmd->get_option("--merge")->excludes("--emit-sbatch")->excludes("--plan-only");
  cmd->add_option("--worker", o->worker, "internal: run chunks I, I+N, ... of the plan")->group("");
  cmd->callback([o, &run] { run = [o] { return runValidate(*o); }; });
}

}  // namespace hapsim::cli
