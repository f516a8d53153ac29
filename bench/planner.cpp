// bench planner: HAP tick time with a full (~500-node) window, and HAP vs Full Tree memory
// after the same sequence of windows along the scripted weave drive the length of the paper's
// scenario 1 (~35 m, bench/shared/planner_world.h), side by side in one run: both modes see
// exactly the same poses and maps; the planner still decides and plans on every tick.
//
// With --from-run SCENARIO.lua it instead runs the scenario closed loop once, recording every
// planner tick's inputs (scenarios/planner_trace.h), and replays those ticks through a fresh
// planner --repeats times, timing each tick with thread CPU time: the replay's p99 is the loop's
// own, over the maps and poses the loop really met, next to the p99 the run measured itself.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bench/bench.h"
#include "bench/shared/planner_world.h"
#include "core/stats.h"
#include "core/thread_cpu.h"
#include "engine/fp_env.h"
#include "planner/hap.h"
#include "planner/registry.h"
#include "scenarios/planner_trace.h"
#include "scenarios/runner.h"
#include "scenarios/scenario.h"

namespace hapsim::bench {
namespace {

using Clock = std::chrono::steady_clock;
using planner::Hap;
using planner::HapParams;
using planner::Mode;
using planner::Plan;
using planner::Pose2;

// the targets of issue 4
constexpr double kTargetTickP99Ms = 2.0;
constexpr double kTargetBytesPerNode = 64.0;
constexpr double kTargetMemoryRatio = 0.2;
// memory samples along the drive (m)
constexpr double kSeriesEveryM = 5.0;
// --from-run: the slowest ticks listed in the JSON
constexpr std::size_t kSlowestTicks = 5;

struct Drive {
  std::vector<double> tick_ms;
  std::vector<std::size_t> nodes;
  nlohmann::json series = nlohmann::json::array();
  planner::PlanStats last;
  std::size_t peak_bytes = 0;
  std::size_t peak_nodes = 0;
};

double percentile(std::vector<double> v, double q) { return quantileNearestRank(std::move(v), q); }
double median(std::vector<double> v) { return quantileNearestRank(std::move(v), 0.5); }

Drive drive(const World& world, Mode mode, const PlannerOptions& o) {
  HapParams p;
  p.mode = mode;
  Hap hap(p);
  Rng rng(o.seed);
  RevealingMap map(world, p.window_size, WeaveDrive::kSensorRadius);
  Drive d;
  const int ticks = WeaveDrive::ticks(o.length);
  double next_sample = 0.0;
  for (int t = -WeaveDrive::kWarmupTicks; t <= ticks; ++t) {
    const double s = WeaveDrive::distanceAt(t);
    const Pose2 pose = WeaveDrive::poseAt(world, s);
    map.update(pose.xy);
    const auto t0 = Clock::now();
    const Plan plan = hap.tick(map, pose, world.goal, planner::Budget{}, rng);
    const auto t1 = Clock::now();
    d.last = plan.stats;
    d.peak_bytes = std::max(d.peak_bytes, plan.stats.bytes);
    d.peak_nodes = std::max(d.peak_nodes, plan.stats.tree_nodes);
    if (t < 0) continue;
    d.tick_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    d.nodes.push_back(plan.stats.tree_nodes);
    if (s + 1e-9 >= next_sample) {
      d.series.push_back({{"s_m", s},
                          {"tree_nodes", plan.stats.tree_nodes},
                          {"tree_nodes_created", plan.stats.tree_nodes_created},
                          {"graph_vertices", plan.stats.graph_vertices},
                          {"graph_edges", plan.stats.graph_edges},
                          {"hazards", plan.stats.hazards},
                          {"bytes", plan.stats.bytes}});
      next_sample += kSeriesEveryM;
    }
  }
  return d;
}

nlohmann::json stats(const planner::PlanStats& s) {
  return {{"tree_nodes", s.tree_nodes},
          {"tree_nodes_created", s.tree_nodes_created},
          {"tree_nodes_pruned", s.tree_nodes_pruned},
          {"graph_vertices", s.graph_vertices},
          {"graph_edges", s.graph_edges},
          {"hazards", s.hazards},
          {"bytes", s.bytes},
          {"tree_bytes", s.tree_bytes},
          {"graph_bytes", s.graph_bytes},
          {"hazard_bytes", s.hazard_bytes},
          {"other_bytes", s.other_bytes}};
}

Result scriptedDrive(const PlannerOptions& o) {
  const World world = hillsWorld(o.length);

  // both modes replay the same drive `repeats` times, interleaved so machine noise hits both;
  // the work is deterministic, so a tick's least time over the replays is its own cost
  std::vector<double> raw_p99s, full_raw_p99s;
  std::vector<double> hap_min, full_min;
  Drive hap, full;
  auto keepMin = [](std::vector<double>& acc, const std::vector<double>& t) {
    if (acc.empty()) acc = t;
    for (std::size_t i = 0; i < t.size(); ++i) acc[i] = std::min(acc[i], t[i]);
  };
  for (int r = 0; r < o.repeats; ++r) {
    hap = drive(world, Mode::hap, o);
    full = drive(world, Mode::full_tree, o);
    keepMin(hap_min, hap.tick_ms);
    keepMin(full_min, full.tick_ms);
    raw_p99s.push_back(percentile(hap.tick_ms, 0.99));
    full_raw_p99s.push_back(percentile(full.tick_ms, 0.99));
    if (!o.quiet)
      std::fprintf(stderr, "replay %d: hap tick p99 %.3f ms, full tree %.3f ms\n", r + 1,
                   raw_p99s.back(), full_raw_p99s.back());
  }

  double mean_nodes = 0.0;
  for (std::size_t n : hap.nodes) mean_nodes += static_cast<double>(n);
  mean_nodes /= std::max<std::size_t>(1, hap.nodes.size());

  const double tick_p50 = percentile(hap_min, 0.5), tick_p99 = percentile(hap_min, 0.99);
  const double bytes_per_node =
      hap.last.tree_nodes > 0
          ? static_cast<double>(hap.last.tree_bytes) / static_cast<double>(hap.last.tree_nodes)
          : 0.0;
  const double hap_bytes = static_cast<double>(hap.last.bytes);
  const double full_bytes = static_cast<double>(full.last.bytes);
  const double ratio = full_bytes > 0 ? hap_bytes / full_bytes : 0.0;
  const double full_p50 = percentile(full_min, 0.5), full_p99 = percentile(full_min, 0.99);

  const nlohmann::json j = {
      {"bench", "planner"},
      {"drive_m", o.length},
      {"ticks", hap.tick_ms.size()},
      {"tick_s", WeaveDrive::kTickS},
      {"seed", o.seed},
      {"repeats", o.repeats},
      {"window_m", HapParams{}.window_size},
      {"sensor_radius_m", WeaveDrive::kSensorRadius},
      {"tick_ms_p50", tick_p50},
      {"tick_ms_p99", tick_p99},
      {"tick_ms_max", percentile(hap_min, 1.0)},
      {"tick_ms_p99_raw", median(raw_p99s)},
      {"full_tree_tick_ms_p99_raw", median(full_raw_p99s)},
      {"timing",
       "per-tick minimum over the replays (deterministic work); *_raw: median of the "
       "replays' own p99"},
      {"window_nodes_mean", mean_nodes},
      {"window_nodes_peak", hap.peak_nodes},
      {"bytes_per_node", bytes_per_node},
      {"node_struct_bytes", planner::Tree::nodeBytes()},
      {"hap_bytes", hap.last.bytes},
      {"full_tree_bytes", full.last.bytes},
      {"memory_ratio", ratio},
      {"hap_peak_bytes", hap.peak_bytes},
      {"full_tree_peak_bytes", full.peak_bytes},
      {"tree_memory_ratio", full.last.tree_bytes > 0 ? static_cast<double>(hap.last.tree_bytes) /
                                                           static_cast<double>(full.last.tree_bytes)
                                                     : 0.0},
      {"live_nodes_ratio", full.last.tree_nodes > 0 ? static_cast<double>(hap.last.tree_nodes) /
                                                          static_cast<double>(full.last.tree_nodes)
                                                    : 0.0},
      {"full_tree_tick_ms_p50", full_p50},
      {"full_tree_tick_ms_p99", full_p99},
      {"full_tree_vs_hap_tick_p99", tick_p99 > 0 ? full_p99 / tick_p99 : 0.0},
      {"hap", stats(hap.last)},
      {"full_tree", stats(full.last)},
      {"hap_series", hap.series},
      {"full_tree_series", full.series},
      {"targets",
       {{"tick_ms_p99", kTargetTickP99Ms},
        {"bytes_per_node", kTargetBytesPerNode},
        {"memory_ratio", kTargetMemoryRatio}}},
      {"met",
       {{"tick_ms_p99", tick_p99 <= kTargetTickP99Ms},
        {"bytes_per_node", bytes_per_node <= kTargetBytesPerNode},
        {"memory_ratio", ratio <= kTargetMemoryRatio}}}};
  if (!o.quiet)
    std::fprintf(stderr,
                 "tick p50 %.3f ms p99 %.3f ms (%.0f nodes in the window); %.1f B/node; "
                 "HAP %zu B vs Full Tree %zu B: ratio %.3f\n",
                 tick_p50, tick_p99, mean_nodes, bytes_per_node, hap.last.bytes, full.last.bytes,
                 ratio);
  return {j, ""};
}

// one replay of every recorded tick: thread CPU time per tick, and the plans' fingerprints
struct Replay {
  std::vector<double> cpu_ms;
  std::vector<std::uint64_t> hashes;
  std::vector<planner::PlanStats> stats;
  std::size_t mismatched = 0;  // ticks whose plan or Rng after differ from the recording
  long first_mismatch = -1;
};

Replay replayTrace(const scenarios::PlannerTrace& trace) {
  Replay r;
  const std::size_t n = trace.ticks.size();
  r.cpu_ms.reserve(n);
  r.hashes.reserve(n);
  r.stats.reserve(n);
  scenarios::PlannerReplay replay(trace);
  while (replay.more()) {
    const std::size_t i = replay.index();
    const double c0 = threadCpuMs();
    const Plan plan = replay.next();
    r.cpu_ms.push_back(threadCpuMs() - c0);
    r.hashes.push_back(scenarios::planHash(plan));
    r.stats.push_back(plan.stats);
    if (r.hashes.back() != trace.ticks[i].plan_hash || !replay.rngMatches()) {
      ++r.mismatched;
      if (r.first_mismatch < 0) r.first_mismatch = static_cast<long>(i);
    }
  }
  return r;
}

Result fromRun(const PlannerOptions& o) {
  scenarios::Scenario sc = scenarios::loadScenario(
      o.from_run, o.overrides, o.seed_given ? std::optional<std::uint64_t>(o.seed) : std::nullopt);

  // the closed-loop run, rendering off, recording the planner's inputs
  scenarios::PlannerTrace trace;
  scenarios::RunObserver observer;
  observer.planner_trace = &trace;
  const scenarios::RunRecord rec = scenarios::runScenario(sc, observer);
  const std::size_t n = trace.ticks.size();
  if (!o.quiet)
    std::fprintf(stderr, "run: %s after %.2f s, %zu planner ticks recorded (%.1f MB)\n",
                 toString(rec.outcome), rec.result["sim_time_s"].get<double>(), n,
                 static_cast<double>(trace.bytes()) / 1e6);

  // the replays, on this thread, one after another; every tick of every replay counts
  engine::pinFloatingPoint();
  std::vector<double> all_ms, replay_p99s;
  std::vector<std::vector<double>> per_tick(n);
  std::size_t mismatched = 0;
  long first_mismatch = -1;
  bool replays_agree = true;
  Replay first;
  for (int k = 0; k < o.repeats; ++k) {
    Replay r = replayTrace(trace);
    all_ms.insert(all_ms.end(), r.cpu_ms.begin(), r.cpu_ms.end());
    for (std::size_t i = 0; i < n; ++i) per_tick[i].push_back(r.cpu_ms[i]);
    replay_p99s.push_back(quantileAtIndex(r.cpu_ms, 0.99));
    mismatched += r.mismatched;
    if (first_mismatch < 0) first_mismatch = r.first_mismatch;
    if (!o.quiet)
      std::fprintf(stderr, "replay %d: tick CPU p99 %.3f ms, %zu ticks differ from the run\n",
                   k + 1, replay_p99s.back(), r.mismatched);
    if (k == 0)
      first = std::move(r);
    else if (r.hashes != first.hashes)
      replays_agree = false;
  }
  const bool matches = mismatched == 0;

  // the loop's own numbers: the run's result.json quantiles (same definition as ours) and the
  // recorded ticks
  std::vector<double> loop_ms;
  loop_ms.reserve(n);
  for (const scenarios::PlannerTickRecord& t : trace.ticks) loop_ms.push_back(t.cpu_ms);
  std::vector<double> tick_medians;
  for (const std::vector<double>& v : per_tick) tick_medians.push_back(quantileAtIndex(v, 0.5));
  double cells = 0;
  for (const scenarios::PlannerTickRecord& t : trace.ticks)
    cells += static_cast<double>(t.map.cols()) * t.map.rows();

  // the slowest ticks by their median over the replays, with what the planner did in them
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  const std::size_t shown = std::min(kSlowestTicks, n);
  std::partial_sort(
      order.begin(), order.begin() + static_cast<long>(shown), order.end(),
      [&](std::size_t a, std::size_t b) { return tick_medians[a] > tick_medians[b]; });
  nlohmann::json slowest = nlohmann::json::array();
  for (std::size_t k = 0; k < shown; ++k) {
    const std::size_t i = order[k];
    const planner::PlanStats& st = first.stats[i];
    slowest.push_back({{"index", i},
                       {"t", trace.ticks[i].t},
                       {"cpu_ms_median", tick_medians[i]},
                       {"loop_cpu_ms", trace.ticks[i].cpu_ms},
                       {"tree_nodes", st.tree_nodes},
                       {"iterations", st.iterations},
                       {"edge_checks", st.edge_checks},
                       {"rewires", st.rewires}});
  }

  const double p99 = quantileAtIndex(all_ms, 0.99);
  const double loop_p99 = rec.result["planner_cpu_ms_p99"].get<double>();
  const nlohmann::json j = {
      {"bench", "planner"},
      {"mode", "from_run"},
      {"scenario", sc.spec.name},
      {"scenario_file", o.from_run},
      {"planner", sc.spec.planner.name},
      {"seed", sc.spec.seed},
      {"outcome", toString(rec.outcome)},
      {"sim_time_s", rec.result["sim_time_s"]},
      {"trajectory_hash", rec.result["trajectory_hash"]},
      {"ticks", n},
      {"repeats", o.repeats},
      {"samples", all_ms.size()},
      {"window_cells_mean", n > 0 ? cells / static_cast<double>(n) : 0.0},
      {"trace_bytes", trace.bytes()},
      {"tick_cpu_ms_p50", quantileAtIndex(all_ms, 0.5)},
      {"tick_cpu_ms_p99", p99},
      {"tick_cpu_ms_max", quantileAtIndex(all_ms, 1.0)},
      {"tick_cpu_ms_p99_per_replay", replay_p99s},
      {"tick_cpu_ms_p99_of_tick_medians", quantileAtIndex(tick_medians, 0.99)},
      {"loop_cpu_ms_p50", rec.result["planner_cpu_ms_p50"]},
      {"loop_cpu_ms_p99", loop_p99},
      {"loop_cpu_ms_max", quantileAtIndex(loop_ms, 1.0)},
      {"loop_tick_ms_p50", rec.result["planner_tick_ms_p50"]},
      {"loop_tick_ms_p99", rec.result["planner_tick_ms_p99"]},
      {"replay_over_loop_cpu_p99", loop_p99 > 0 ? p99 / loop_p99 : 0.0},
      {"replay_matches", matches},
      {"replays_agree", replays_agree},
      {"mismatched_ticks", mismatched},
      {"first_mismatch_tick", first_mismatch >= 0 ? nlohmann::json(first_mismatch) : nullptr},
      {"slowest_ticks", slowest},
      {"timing",
       "thread CPU time per tick over every tick of every replay (quantiles at index floor(q*n), "
       "as result.json's); loop_*: the run's own ticks on its worker thread"},
      {"target_tick_ms_p99", kTargetTickP99Ms},
      {"met", {{"tick_ms_p99", p99 <= kTargetTickP99Ms}}}};
  if (!o.quiet)
    std::fprintf(stderr,
                 "%zu ticks x %d replays: tick CPU p50 %.3f ms p99 %.3f ms max %.3f ms; the loop's "
                 "own p99 %.3f ms; replay %s the run\n",
                 n, o.repeats, j["tick_cpu_ms_p50"].get<double>(), p99,
                 j["tick_cpu_ms_max"].get<double>(), loop_p99,
                 matches ? "matches" : "DIFFERS from");
  if (matches) return {j, ""};
  // a replay that diverges measures other ticks than the loop's
  char failure[200];
  std::snprintf(failure, sizeof failure,
                "bench planner: %zu replayed ticks differ from the run (first: tick %ld)%s",
                mismatched, first_mismatch,
                replays_agree ? "" : "; the replays also differ from each other");
  return {j, failure};
}

}  // namespace

Result benchPlanner(const PlannerOptions& o) {
  return o.from_run.empty() ? scriptedDrive(o) : fromRun(o);
}

}  // namespace hapsim::bench
