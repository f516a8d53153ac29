#include "scenarios/planner_schema.h"

#include <lua.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/input_error.h"
#include "planner/registry.h"
#include "scenarios/lua_state.h"
#include "scenarios/table_reader.h"

namespace hapsim::scenarios {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ranges here only keep the numbers sane for the reader; the params' validate() is the authority
void readBudget(TableReader& t, planner::Budget& b) {
  long long v = 0;
  if (t.integer("iterations", v, 0, 1'000'000)) b.iterations = static_cast<int>(v);
  if (t.integer("rewire_random", v, 0, 1'000'000)) b.rewire_random = static_cast<int>(v);
  if (t.integer("rewire_root", v, 0, 1'000'000)) b.rewire_root = static_cast<int>(v);
  t.finish();
}

void readFollower(TableReader& t, planner::FollowerParams& f) {
  t.number("max_speed", f.max_speed, 0, 10, "m/s");
  t.number("max_accel", f.max_accel, 0, 20, "m/s^2");
  t.number("max_decel", f.max_decel, 0, 20, "m/s^2");
  t.number("max_yaw_rate", f.max_yaw_rate, 0, 10, "rad/s");
  t.number("max_yaw_accel", f.max_yaw_accel, 0, 100, "rad/s^2");
  t.number("lookahead_min", f.lookahead_min, 0, 10, "m");
  t.number("lookahead_gain", f.lookahead_gain, 0, 10, "s");
  t.number("max_lat_accel", f.max_lat_accel, 0, 20, "m/s^2");
  double deg = 0;
  t.number("slope_full_slow", f.slope_full_slow, 0, 100);
  if (t.number("slope_full_slow_deg", deg, 0, 89, "deg"))
    f.slope_full_slow = planner::slopeFromDeg(deg);
  t.number("slope_speed_min_ratio", f.slope_speed_min_ratio, 0, 1);
  t.number("rotate_in_place_angle", f.rotate_in_place_angle, 0, M_PI, "rad");
  t.number("stop_distance", f.stop_distance, 0, 10, "m");
  t.number("turn_check_radius", f.turn_check_radius, 0, 5, "m");

  t.number("reverse_speed", f.reverse_speed, 0, 10, "m/s");
  t.number("max_reverse", f.max_reverse, 0, 10, "m");
  t.boolean("sweep_check", f.sweep_check);
  t.number("energy_speed_ratio", f.energy_speed_ratio, 0, 10);
  t.finish();
}

template <class E>
void readEnum(TableReader& t, const char* key, E& out,
              std::initializer_list<std::pair<const char*, E>> options) {
  std::string s;
  if (!t.string(key, s)) return;
  std::string list;
  for (const auto& [name, value] : options) {
    if (s == name) {
      out = value;
      return;
    }
    list += (list.empty() ? "" : ", ") + std::string(name);
  }
  t.fail(key, "one of " + list);
}

// "<field> = <value>: expected ..." from validate() -> file:line of that field
template <class F>
void validated(TableReader& t, F&& validate) {
  try {
    validate();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    const std::string field = msg.substr(0, msg.find_first_of(" =:"));
    throw InputError(t.where(field.c_str()) + t.path() + "." + msg);
  }
}

}  // namespace

PlannerSpec readPlanner(TableReader& t, const PlannerSpec& base) {
  PlannerSpec s = base;
  planner::HapParams& p = s.params;
  using planner::Mode;
  if (t.string("name", s.name) && !planner::findPlanner(s.name))
    t.fail("name", "one of " + planner::plannerNames());
  readEnum(t, "mode", p.mode, {{"hap", Mode::hap}, {"full_tree", Mode::full_tree}});
  t.number("window_size", p.window_size, 0, 1000, "m");
  t.number("step", p.step, 0, 100, "m");
  t.number("neighbor_radius", p.neighbor_radius, 0, 100, "m");
  t.number("min_node_distance", p.min_node_distance, 0, 100, "m");
  t.number("goal_bias", p.goal_bias, 0, 1);
  long long v = 0;
  if (t.integer("sample_retries", v, 0, 1000)) p.sample_retries = static_cast<int>(v);
  // α and β: ratios, or α in degrees
  double deg = 0;
  t.number("slope_max", p.slope_max, 0, 100);
  if (t.number("slope_max_deg", deg, 0, 89, "deg")) p.slope_max = planner::slopeFromDeg(deg);
  // β = "inf" switches the sum check off (the reference code's endpoint-only ablation)
  std::string inf;
  if (t.type("slope_sum_max") == LUA_TSTRING && t.choice("slope_sum_max", inf, {"inf"}))
    p.slope_sum_max = kInf;
  else
    t.number("slope_sum_max", p.slope_sum_max, 0, kInf);
  if (t.integer("meta_segments", v, 1, 1024)) p.meta_segments = static_cast<int>(v);
  t.number("meta_segment_length", p.meta_segment_length, 0, 10, "m");
  t.number("footprint_half_width", p.footprint_half_width, 0, 5, "m");
  t.number("node_clearance_ahead", p.node_clearance_ahead, 0, 5, "m");
  t.number("turn_clearance_radius", p.turn_clearance_radius, 0, 5, "m");
  t.boolean("unknown_is_infeasible", p.unknown_is_infeasible);
  if (t.integer("saturation_sectors", v, 1, 8)) p.saturation_sectors = static_cast<int>(v);
  readEnum(t, "sector_rule", p.sector_rule,
           {{"paper_round", planner::SectorRule::paper_round},
            {"code_ceil", planner::SectorRule::code_ceil}});
  t.boolean("saturate_leaves_only", p.saturate_leaves_only);
  readEnum(t, "hazard_mode", p.hazard_mode,
           {{"hard", planner::HazardMode::hard}, {"soft", planner::HazardMode::soft}});
  t.number("hazard_radius", p.hazard_radius, 0, 10, "m");
  t.number("soft_hazard_radius", p.soft_hazard_radius, 0, 10, "m");
  t.number("soft_max_penalty", p.soft_max_penalty, 0, 1e6);
  t.number("soft_regression", p.soft_regression, 0, 1e6);
  t.number("frontier_radius", p.frontier_radius, 0, 10, "m");
  t.number("frontier_known_max", p.frontier_known_max, 0, 1);
  if (t.integer("min_local_candidates", v, 1, 100000)) p.min_local_candidates = static_cast<int>(v);
  t.number("visited_radius", p.visited_radius, 0, 100, "m");
  readEnum(t, "cost_model", p.cost_model,
           {{"paper", planner::CostModelKind::paper}, {"code", planner::CostModelKind::code}});
  t.number("cost_w_length", p.cost_w_length, 0, 1e6);
  t.number("cost_w_gradient", p.cost_w_gradient, 0, 1e6);
  t.number("cost_lambda", p.cost_lambda, 0, 100);
  readEnum(
      t, "decide_on", p.decide_on,
      {{"root_change", planner::DecideOn::root_change}, {"arrival", planner::DecideOn::arrival}});
  t.number("root_change_distance", p.root_change_distance, 0, 10, "m");
  t.number("subgoal_tolerance", p.subgoal_tolerance, 0, 10, "m");
  t.number("subgoal_switch_margin", p.subgoal_switch_margin, 0, 100, "m");
  if (t.integer("no_frontier_patience", v, 1, 1'000'000'000))
    p.no_frontier_patience = static_cast<int>(v);
  if (t.integer("progress_patience", v, 0, 1'000'000'000))
    p.progress_patience = static_cast<int>(v);
  t.number("progress_min_distance", p.progress_min_distance, 0, 100, "m");
  t.number("progress_new_ground", p.progress_new_ground, 0, 100, "m");
  if (t.integer("stall_patience", v, 0, 1'000'000'000)) p.stall_patience = static_cast<int>(v);
  t.number("stall_distance", p.stall_distance, 0, 10, "m");
  t.number("graph_vertex_spacing", p.graph_vertex_spacing, 0, 10, "m");
  t.number("graph_edge_radius", p.graph_edge_radius, 0, 20, "m");
  t.boolean("shortcut_path", p.shortcut_path);
  if (t.integer("smooth_passes", v, 0, 8)) p.smooth_passes = static_cast<int>(v);

  if (t.pushTable("budget")) {
    TableReader b(t.lua(), -1, t.childPath("budget"));
    readBudget(b, s.budget);
    lua_pop(t.L(), 1);
  }
  if (t.pushTable("follower")) {
    TableReader f(t.lua(), -1, t.childPath("follower"));
    readFollower(f, s.follower);
    validated(f, [&] { s.follower.validate(); });
    lua_pop(t.L(), 1);
  }
  t.finish();
  validated(t, [&] { p.validate(); });
  // the planner's own switches (an ablation's) must leave valid parameters too
  validated(t, [&] { planner::effectiveParams(s.name, p).validate(); });
  return s;
}

}  // namespace hapsim::scenarios
