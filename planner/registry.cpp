#include "planner/registry.h"

#include <limits>
#include <stdexcept>
#include <utility>

#include "planner/example_planner.h"
#include "planner/greedy_planner.h"
#include "planner/hap_planner.h"
#include "planner/oracle.h"

namespace hapsim::planner {
namespace {

// a Hap under `name`, with or without the history graph
PlannerInfo hapEntry(std::string name, std::string summary, std::function<void(HapParams&)> adjust,
                     bool history_graph = true) {
  PlannerInfo info{name, std::move(summary), std::move(adjust), nullptr, false};
  info.make = [name, history_graph](const HapParams& p) -> std::unique_ptr<Planner> {
    return std::make_unique<HapPlanner>(name, p, history_graph);
  };
  return info;
}

std::vector<PlannerInfo> builtins() {
  std::vector<PlannerInfo> v;
  v.push_back(hapEntry("hap", "HAP as configured (planner.mode picks hap or full_tree)", nullptr));
  v.push_back(hapEntry("full_tree", "the paper's Full Tree baseline: HAP without the window prune",
                       [](HapParams& p) { p.mode = Mode::full_tree; }));
  v.push_back(hapEntry("hap_local", "ablation: HAP whose decisions never use the history graph",
                       nullptr, false));
  // soft hazards at penalty 1: a saturated node is still dropped, but no region is forbidden
  // or penalised around it
  v.push_back(hapEntry("hap_no_bubbles", "ablation: HAP without hazard bubbles", [](HapParams& p) {
    p.hazard_mode = HazardMode::soft;
    p.soft_max_penalty = 1.0;
  }));
  // the authors' code: one segment per tree edge (its endpoints' slope), no β
  v.push_back(hapEntry("hap_endpoint_slope",
                       "ablation: HAP with the authors' code's endpoint slope check (one segment "
                       "per tree edge, no beta) instead of meta-segments",
                       [](HapParams& p) {
                         p.meta_segments = 1;
                         p.meta_segment_length = 0.0;
                         p.slope_sum_max = std::numeric_limits<double>::infinity();
                       }));
  v.push_back({"greedy_local",
               "baseline: a goal-biased local planner without memory (a fan of straight legs)",
               nullptr,
               [](const HapParams& p) -> std::unique_ptr<Planner> {
                 return std::make_unique<GreedyLocalPlanner>(p);
               },
               false});
  v.push_back({"oracle",
               "the shortest feasible path on the TRUE terrain (ground truth; A* on the map "
               "lattice, 16-connected)",
               nullptr,
               [](const HapParams& p) -> std::unique_ptr<Planner> {
                 return std::make_unique<OraclePlanner>(p);
               },
               true});
  v.push_back({"example_straight", "docs/planner.md's example: straight at the goal while feasible",
               nullptr,
               [](const HapParams& p) -> std::unique_ptr<Planner> {
                 return std::make_unique<StraightLinePlanner>(p);
               },
               false});
  return v;
}

std::vector<PlannerInfo>& table() {
  static std::vector<PlannerInfo> t = builtins();
  return t;
}

bool goodName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

const PlannerInfo& require(const std::string& name) {
  const PlannerInfo* info = findPlanner(name);
  if (!info)
    throw std::invalid_argument("planner '" + name + "' is not known: expected one of " +
                                plannerNames());
  return *info;
}

}  // namespace

const std::vector<PlannerInfo>& planners() { return table(); }

const PlannerInfo* findPlanner(const std::string& name) {
  for (const PlannerInfo& p : table())
    if (p.name == name) return &p;
  return nullptr;
}

std::string plannerNames() {
  std::string s;
  for (const PlannerInfo& p : table()) {
    if (!s.empty()) s += ", ";
    s += p.name;
  }
  return s;
}

void registerPlanner(PlannerInfo info) {
  if (!goodName(info.name))
    throw std::invalid_argument("planner name '" + info.name + "': expected [a-z0-9_]+");
  if (findPlanner(info.name))
    throw std::invalid_argument("planner '" + info.name + "' is registered already");
  if (!info.make) throw std::invalid_argument("planner '" + info.name + "': no make function");
  table().push_back(std::move(info));
}

HapParams effectiveParams(const std::string& name, const HapParams& params) {
  const PlannerInfo& info = require(name);
  HapParams p = params;
  if (info.adjust) info.adjust(p);
  return p;
}

std::unique_ptr<Planner> makePlanner(const std::string& name, const HapParams& params) {
  return require(name).make(effectiveParams(name, params));
}

}  // namespace hapsim::planner
