// hapsim bench planner: HAP tick time with a full (~500-node) window, and HAP vs Full Tree memory
// after the same sequence of windows along a scripted drive the length of the paper's scenario 1
// (~35 m), side by side in one run. The drive is scripted (not planner-driven) so both modes see
// exactly the same poses and maps; the planner still decides and plans on every tick.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "apps/hapsim/commands.h"
#include "core/stats.h"
#include "planner/hap.h"
#include "planner/testing/worlds.h"

namespace hapsim::cli {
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
// the drive: 1 m/s, a planner tick every 0.1 s, a gentle weave so windows overlap unevenly
constexpr double kSpeed = 1.0;         // m/s
constexpr double kTickS = 0.1;         // s
constexpr double kWeaveAmp = 1.5;      // m
constexpr double kWeaveLength = 4.0;   // m per radian
constexpr double kSensorRadius = 6.0;  // m: about half the 12 m window, like the LiDAR map
constexpr int kWarmupTicks = 30;       // standing ticks that fill the first window
constexpr double kSeriesEveryM = 5.0;  // memory samples along the drive

struct BenchPlannerOptions {
  double length = 35.0;  // m
  int repeats = 5;       // replays of the drive per mode (per-tick minimum taken)
  std::uint64_t seed = 1;
  bool json = false;
};

struct Drive {
  std::vector<double> tick_ms;
  std::vector<std::size_t> nodes;
  nlohmann::json series = nlohmann::json::array();
  planner::PlanStats last;
  std::size_t peak_bytes = 0;
  std::size_t peak_nodes = 0;
};

Pose2 poseAt(double s, const planner::testing::World& w) {
  const double y = w.start.y() + kWeaveAmp * std::sin(s / kWeaveLength);
  const double dy = kWeaveAmp / kWeaveLength * std::cos(s / kWeaveLength);
  return {{w.start.x() + s, y}, std::atan(dy)};
}

double percentile(std::vector<double> v, double q) { return quantileNearestRank(std::move(v), q); }
double median(std::vector<double> v) { return quantileNearestRank(std::move(v), 0.5); }

Drive drive(const planner::testing::World& world, Mode mode, const BenchPlannerOptions& o) {
  HapParams p;
  p.mode = mode;
  Hap hap(p);
  planner::Rng rng(o.seed);
  planner::testing::RevealingMap map(world, p.window_size, kSensorRadius);
  Drive d;
  const int ticks = static_cast<int>(std::lround(o.length / (kSpeed * kTickS)));
  double next_sample = 0.0;
  for (int t = -kWarmupTicks; t <= ticks; ++t) {
    const double s = std::max(0, t) * kSpeed * kTickS;
    const Pose2 pose = poseAt(s, world);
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

int runBenchPlanner(const BenchPlannerOptions& o) {
  const planner::testing::World world = planner::testing::hillsWorld(o.length);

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
    if (!o.json)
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
      {"tick_s", kTickS},
      {"seed", o.seed},
      {"repeats", o.repeats},
      {"window_m", HapParams{}.window_size},
      {"sensor_radius_m", kSensorRadius},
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
  if (!o.json)
    std::fprintf(stderr,
                 "tick p50 %.3f ms p99 %.3f ms (%.0f nodes in the window); %.1f B/node; "
                 "HAP %zu B vs Full Tree %zu B: ratio %.3f\n",
                 tick_p50, tick_p99, mean_nodes, bytes_per_node, hap.last.bytes, full.last.bytes,
                 ratio);
  std::cout << j.dump(o.json ? 2 : -1) << "\n";
  return kExitOk;
}

}  // namespace

void addBenchPlannerCommand(CLI::App& bench, Runner& run) {
  auto o = std::make_shared<BenchPlannerOptions>();
  auto* cmd = bench.add_subcommand(
      "planner", "HAP tick time (p50/p99) and HAP vs Full Tree memory over the same drive");
  cmd->add_option("--length", o->length, "Drive length (m); the paper's scenario 1 is ~35 m")
      ->check(CLI::Range(5.0, 500.0));
  cmd->add_option("--repeats", o->repeats, "Replays of the drive per mode (per-tick minimum)")
      ->check(CLI::Range(1, 50));
  cmd->add_option("--seed", o->seed, "Planner RNG seed");
  cmd->add_flag("--json", o->json, "Print one JSON object (pretty) and no progress lines");
  cmd->callback([o, &run] { run = [o] { return runBenchPlanner(*o); }; });
}

}  // namespace hapsim::cli
