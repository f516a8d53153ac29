// hapsim benchmark: planners x tasks x seeds, each run a `hapsim run` process (the sweep
// machinery: resumable, --jobs, --shard), then leaderboard.json and leaderboard.html over every
// run present: per planner the success rate with its 95 % Wilson interval, tip-overs, SPL mean
// with a 95 % interval, median path ratio, time to goal, planner CPU per tick; per task a table.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "apps/hapsim/commands.h"
#include "apps/hapsim/process.h"
#include "apps/hapsim/sweep_exec.h"
#include "core/input_error.h"
#include "core/outcome.h"
#include "core/stats.h"
#include "planner/registry.h"
#include "scenarios/atomic_file.h"
#include "scenarios/sweep.h"

namespace hapsim::cli {

namespace fs = std::filesystem;

namespace {

struct BenchmarkOptions {
  std::string file;
  std::string planners;  // a,b,c: replaces the suite's list
  std::string out;       // default runs/benchmark-<name>
  int jobs = 0;
  std::string shard = "1/1";
  bool render = false;
  bool force = false;
  bool strict = false;
  bool merge = false;
  int emit_sbatch = 0;
  std::vector<std::string> set;
};

// 95 % two-sided normal quantile
constexpr double kZ95 = 1.959963984540054;

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  if (out.empty() && !s.empty())
    throw InputError("--planners " + s + ": expected a comma-separated list of planner names");
  return out;
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// what one planner (or one planner on one task) scored over its runs
struct Tally {
  int runs = 0, reached = 0, tip_overs = 0;
  std::vector<double> spl, path_ratio, time_to_goal, cpu_p99;
  std::map<std::string, int> outcomes;
  bool ground_truth = false;

  void add(const nlohmann::json& r) {
    ++runs;
    // finishedRunResult checked the name
    const Outcome outcome = parseRunOutcome(r["outcome"].get<std::string>(), "result.json");
    ++outcomes[toString(outcome)];
    reached += outcome == Outcome::reached;
    tip_overs += r.value("tip_overs", outcome == Outcome::tipped ? 1 : 0);
    ground_truth = ground_truth || r.value("ground_truth", false);
    auto take = [&](const char* k, std::vector<double>& v) {
      if (r.contains(k) && r[k].is_number()) v.push_back(r[k].get<double>());
    };
    take("spl", spl);
    take("path_ratio", path_ratio);
    take("time_to_goal_s", time_to_goal);
    take("planner_cpu_ms_p99", cpu_p99);
  }

  nlohmann::json json() const {
    const auto [lo, hi] = wilsonInterval(reached, runs, kZ95);
    double mean = NAN, half = NAN;
    if (!spl.empty()) {
      double s = 0, s2 = 0;
      for (double x : spl) s += x;
      mean = s / spl.size();
      for (double x : spl) s2 += (x - mean) * (x - mean);
      half = spl.size() > 1 ? kZ95 * std::sqrt(s2 / (spl.size() - 1) / spl.size()) : NAN;
    }
    return {{"runs", runs},
            {"reached", reached},
            {"success_rate", runs ? static_cast<double>(reached) / runs : 0.0},
            {"success_ci95", {lo, hi}},
            {"tip_overs", tip_overs},
            {"spl_mean", num(mean)},
            {"spl_ci95", std::isfinite(half) ? nlohmann::json({std::max(0.0, mean - half),
                                                               std::min(1.0, mean + half)})
                                             : nlohmann::json()},
            {"spl_runs", spl.size()},
            {"path_ratio_median", num(medianMidpoint(path_ratio))},
            {"time_to_goal_s_median", num(medianMidpoint(time_to_goal))},
            {"planner_cpu_ms_p99_median", num(medianMidpoint(cpu_p99))},
            {"planner_cpu_ms_p99_max",
             cpu_p99.empty() ? nlohmann::json()
                             : nlohmann::json(*std::max_element(cpu_p99.begin(), cpu_p99.end()))},
            {"ground_truth", ground_truth},
            {"outcomes", outcomes}};
  }
};

std::string fmt(const nlohmann::json& v, const char* f = "%.3f") {
  if (!v.is_number()) return "–";
  char b[64];
  std::snprintf(b, sizeof b, f, v.get<double>());
  return b;
}

std::string interval(const nlohmann::json& v) {
  if (!v.is_array()) return "–";
  return "[" + fmt(v[0], "%.2f") + ", " + fmt(v[1], "%.2f") + "]";
}

// one horizontal bar per planner with its interval as a whisker (values in [0, 1])
std::string barChart(const std::string& title, const nlohmann::json& planners, const char* value,
                     const char* ci) {
  const int row = 22, label = 170, width = 360;
  std::string s = "<h3>" + title + "</h3>\n<svg width='" + std::to_string(label + width + 60) +
                  "' height='" + std::to_string(row * static_cast<int>(planners.size()) + 10) +
                  "' font-family='sans-serif' font-size='12'>\n";
  int y = 4;
  for (const auto& [name, p] : planners.items()) {
    const double v = p[value].is_number() ? p[value].get<double>() : 0.0;
    s += "<text x='0' y='" + std::to_string(y + 14) + "'>" + name + "</text>";
    s += "<rect x='" + std::to_string(label) + "' y='" + std::to_string(y + 3) + "' width='" +
         std::to_string(static_cast<int>(v * width)) + "' height='14' fill='" +
         (p.value("ground_truth", false) ? "#999" : "#4a7bd0") + "'/>";
    if (p[ci].is_array()) {
      const int x0 = label + static_cast<int>(p[ci][0].get<double>() * width);
      const int x1 = label + static_cast<int>(p[ci][1].get<double>() * width);
      s += "<line x1='" + std::to_string(x0) + "' x2='" + std::to_string(x1) + "' y1='" +
           std::to_string(y + 10) + "' y2='" + std::to_string(y + 10) +
           "' stroke='black' stroke-width='2'/>";
    }
    s += "<text x='" + std::to_string(label + width + 5) + "' y='" + std::to_string(y + 14) + "'>" +
         fmt(p[value], "%.2f") + "</text>\n";
    y += row;
  }
  return s + "</svg>\n";
}

std::string leaderboardHtml(const nlohmann::json& lb) {
  std::string h =
      "<!doctype html>\n<html><head><meta charset='utf-8'><title>hapsim benchmark " +
      lb["benchmark"].get<std::string>() +
      "</title><style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
      "td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}td:first-child,"
      "th:first-child{text-align:left}</style></head><body>\n<h1>Benchmark " +
      lb["benchmark"].get<std::string>() + "</h1>\n<p>" +
      std::to_string(lb["completed"].get<int>()) + " of " + std::to_string(lb["runs"].get<int>()) +
      " runs present. SPL = success &middot; oracle / max(path, oracle), the oracle being the "
      "shortest feasible path on the true terrain. Planners marked <b>ground truth</b> see the "
      "true terrain: they are the yardstick, not competitors.</p>\n";
  h += "<h2>Planners</h2>\n<table><tr><th>planner</th><th>runs</th><th>success</th><th>95 % "
       "interval</th><th>tip-overs</th><th>SPL mean</th><th>95 % interval</th><th>median path "
       "ratio</th><th>median time to goal (s)</th><th>median tick p99 CPU (ms)</th></tr>\n";
  for (const auto& [name, p] : lb["planners"].items())
    h += "<tr><td>" + name + (p.value("ground_truth", false) ? " (ground truth)" : "") +
         "</td><td>" + std::to_string(p["runs"].get<int>()) + "</td><td>" +
         fmt(p["success_rate"], "%.2f") + "</td><td>" + interval(p["success_ci95"]) + "</td><td>" +
         std::to_string(p["tip_overs"].get<int>()) + "</td><td>" + fmt(p["spl_mean"]) +
         "</td><td>" + interval(p["spl_ci95"]) + "</td><td>" + fmt(p["path_ratio_median"]) +
         "</td><td>" + fmt(p["time_to_goal_s_median"], "%.1f") + "</td><td>" +
         fmt(p["planner_cpu_ms_p99_median"], "%.2f") + "</td></tr>\n";
  h += "</table>\n";
  h += barChart("Success rate (95 % Wilson interval)", lb["planners"], "success_rate",
                "success_ci95");
  h += barChart("SPL (95 % interval)", lb["planners"], "spl_mean", "spl_ci95");
  h += "<h2>Tasks</h2>\n<table><tr><th>task</th><th>planner</th><th>reached</th><th>tip-overs</"
       "th><th>SPL mean</th><th>median path ratio</th><th>outcomes</th></tr>\n";
  for (const auto& [task, per] : lb["tasks"].items())
    for (const auto& [name, p] : per.items()) {
      std::string outcomes;
      for (const auto& [k, c] : p["outcomes"].items())
        outcomes += k + " " + std::to_string(c.get<int>()) + " ";
      h += "<tr><td>" + task + "</td><td>" + name + "</td><td>" +
           std::to_string(p["reached"].get<int>()) + "/" + std::to_string(p["runs"].get<int>()) +
           "</td><td>" + std::to_string(p["tip_overs"].get<int>()) + "</td><td>" +
           fmt(p["spl_mean"]) + "</td><td>" + fmt(p["path_ratio_median"]) + "</td><td>" + outcomes +
           "</td></tr>\n";
    }
  return h + "</table>\n</body></html>\n";
}

int runBenchmark(const BenchmarkOptions& o) {
  const std::vector<std::string> only = splitList(o.planners);
  const scenarios::BenchmarkSpec spec = scenarios::loadBenchmark(o.file, only);
  SweepExecOptions e;
  e.out = o.out.empty() ? fs::path("runs") / ("benchmark-" + spec.name) : fs::path(o.out);
  copyBatchOptions(o, e);
  e.what = "benchmark";
  e.command = {selfExe(), "benchmark", o.file, "--out", e.out.string()};
  if (!o.planners.empty()) e.command.insert(e.command.end(), {"--planners", o.planners});
  if (o.render) e.command.push_back("--render");
  const int code = executeSweep(spec.sweep, e);
  if (o.emit_sbatch) return code;

  // the leaderboard over every run present, in the suite's order (the same whatever --jobs or
  // --shard made them)
  std::map<std::string, Tally> by_planner;
  std::map<std::string, std::map<std::string, Tally>> by_task;
  int present = 0;
  for (size_t i = 0; i < spec.sweep.runs.size(); ++i) {
    const nlohmann::json r =
        finishedRunResult(e.out / "runs" / spec.sweep.runs[i].id / "result.json");
    if (r.is_null()) continue;
    ++present;
    by_planner[spec.runs[i].planner].add(r);
    by_task[spec.runs[i].task][spec.runs[i].planner].add(r);
  }
  nlohmann::json lb = {{"benchmark", spec.name},
                       {"runs", spec.sweep.runs.size()},
                       {"completed", present},
                       {"planners", nlohmann::json::object()},
                       {"tasks", nlohmann::json::object()}};
  // nlohmann's object keeps keys sorted: the order below is the suite's only in `planner_order`
  lb["planner_order"] = spec.planners;
  lb["task_order"] = spec.tasks;
  for (const std::string& p : spec.planners)
    if (by_planner.count(p)) lb["planners"][p] = by_planner[p].json();
  for (const std::string& t : spec.tasks)
    for (const std::string& p : spec.planners)
      if (by_task[t].count(p)) lb["tasks"][t][p] = by_task[t][p].json();
  writeFileAtomic((e.out / "leaderboard.json").string(), lb.dump(2) + "\n");
  writeFileAtomic((e.out / "leaderboard.html").string(), leaderboardHtml(lb));

  std::printf("%-20s %5s %8s %15s %5s %6s %7s\n", "planner", "runs", "success", "95% interval",
              "tips", "SPL", "ratio");
  for (const std::string& p : spec.planners) {
    if (!lb["planners"].contains(p)) continue;
    const nlohmann::json& j = lb["planners"][p];
    std::printf("%-20s %5d %8s %15s %5d %6s %7s\n", p.c_str(), j["runs"].get<int>(),
                fmt(j["success_rate"], "%.2f").c_str(), interval(j["success_ci95"]).c_str(),
                j["tip_overs"].get<int>(), fmt(j["spl_mean"], "%.2f").c_str(),
                fmt(j["path_ratio_median"], "%.2f").c_str());
  }
  std::printf("leaderboard: %s\n", (e.out / "leaderboard.html").string().c_str());
  return code;
}

}  // namespace

void addBenchmarkCommand(CLI::App& parent, Runner& run) {
  auto o = std::make_shared<BenchmarkOptions>();
  auto* cmd = parent.add_subcommand(
      "benchmark",
      "Planners x tasks x seeds (a suite script), resumable; writes leaderboard.json/.html");
  cmd->add_option("suite", o->file, "Benchmark suite (.lua)")->required()->check(CLI::ExistingFile);
  cmd->add_option(
      "--planners", o->planners,
      "Comma-separated planners, replacing the suite's list: " + planner::plannerNames());
  cmd->add_option("--out", o->out, "Benchmark folder (default runs/benchmark-<name>)");
  addBatchOptions(cmd, *o);
  cmd->callback([o, &run] { run = [o] { return runBenchmark(*o); }; });
}

}  // namespace hapsim::cli
