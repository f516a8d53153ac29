#include "planner/params.h"

#include <sstream>
#include <stdexcept>

namespace hapsim::planner {
namespace {

// one line: "<field> = <value>: expected <range>"
[[noreturn]] void fail(const char* field, double value, const std::string& expected) {
  std::ostringstream os;
  os.precision(17);
  os << field << " = " << value << ": expected " << expected;
  throw std::invalid_argument(os.str());
}

// lo/hi open or closed; NaN always fails
void range(const char* field, double v, double lo, bool lo_open, double hi, bool hi_open) {
  const bool ok_lo = lo_open ? v > lo : v >= lo;
  const bool ok_hi = hi_open ? v < hi : v <= hi;
  if (std::isnan(v) || !ok_lo || !ok_hi) {
    std::ostringstream os;
    os << "a value in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
    fail(field, v, os.str());
  }
}
void closed(const char* f, double v, double lo, double hi) { range(f, v, lo, false, hi, false); }
void openLo(const char* f, double v, double lo, double hi) { range(f, v, lo, true, hi, false); }

}  // namespace

void HapParams::validate() const {
  closed("window_size", window_size, 1.0, 500.0);
  openLo("step", step, 0.0, 10.0);
  closed("neighbor_radius", neighbor_radius, step, 20.0);
  openLo("min_node_distance", min_node_distance, 0.0, step);
  range("goal_bias", goal_bias, 0.0, false, 1.0, true);
  closed("sample_retries", sample_retries, 0, 1000);
  openLo("slope_max", slope_max, 0.0, 100.0);
  if (!(slope_sum_max > 0.0)) fail("slope_sum_max", slope_sum_max, "a value in (0, inf]");
  closed("meta_segments", meta_segments, 1, 1024);
  closed("meta_segment_length", meta_segment_length, 0.0, 10.0);
  closed("footprint_half_width", footprint_half_width, 0.0, 5.0);
  closed("node_clearance_ahead", node_clearance_ahead, 0.0, 5.0);
  closed("turn_clearance_radius", turn_clearance_radius, 0.0, 5.0);
  closed("saturation_sectors", saturation_sectors, 1, 8);
  openLo("hazard_radius", hazard_radius, 0.0, 10.0);
  openLo("soft_hazard_radius", soft_hazard_radius, 0.0, 10.0);
  closed("soft_max_penalty", soft_max_penalty, 1.0, 1e6);
  closed("soft_regression", soft_regression, 0.0, 1e6);
  openLo("frontier_radius", frontier_radius, 0.0, 10.0);
  closed("frontier_known_max", frontier_known_max, 0.0, 1.0);
  closed("min_local_candidates", min_local_candidates, 1, 100000);
  closed("visited_radius", visited_radius, 0.0, 100.0);
  closed("cost_w_length", cost_w_length, 0.0, 1e6);
  closed("cost_w_gradient", cost_w_gradient, 0.0, 1e6);
  closed("cost_lambda", cost_lambda, 0.0, 100.0);
  closed("subgoal_switch_margin", subgoal_switch_margin, 0.0, 1e6);
  openLo("root_change_distance", root_change_distance, 0.0, 10.0);
  openLo("subgoal_tolerance", subgoal_tolerance, 0.0, 10.0);
  openLo("goal_tolerance", goal_tolerance, 0.0, 10.0);
  closed("no_frontier_patience", no_frontier_patience, 1, 1e9);
  closed("progress_patience", progress_patience, 0, 1e9);
  openLo("progress_min_distance", progress_min_distance, 0.0, 100.0);
  openLo("progress_new_ground", progress_new_ground, 0.0, 100.0);
  closed("stall_patience", stall_patience, 0, 1e9);
  openLo("stall_distance", stall_distance, 0.0, 10.0);
  openLo("graph_vertex_spacing", graph_vertex_spacing, 0.0, 10.0);
  closed("graph_edge_radius", graph_edge_radius, graph_vertex_spacing, 20.0);
  closed("smooth_passes", smooth_passes, 0, 8);
}

void FollowerParams::validate() const {
  openLo("max_speed", max_speed, 0.0, 10.0);
  openLo("max_accel", max_accel, 0.0, 20.0);
  openLo("max_decel", max_decel, 0.0, 20.0);
  openLo("max_yaw_rate", max_yaw_rate, 0.0, 10.0);
  openLo("max_yaw_accel", max_yaw_accel, 0.0, 100.0);
  openLo("lookahead_min", lookahead_min, 0.0, 10.0);
  closed("lookahead_gain", lookahead_gain, 0.0, 10.0);
  openLo("max_lat_accel", max_lat_accel, 0.0, 20.0);
  openLo("slope_full_slow", slope_full_slow, 0.0, 100.0);
  openLo("slope_speed_min_ratio", slope_speed_min_ratio, 0.0, 1.0);
  openLo("rotate_in_place_angle", rotate_in_place_angle, 0.0, kPi);
  openLo("stop_distance", stop_distance, 0.0, 10.0);
  closed("turn_check_radius", turn_check_radius, 0.0, 5.0);
  openLo("reverse_speed", reverse_speed, 0.0, 10.0);
  closed("max_reverse", max_reverse, 0.0, 10.0);
  closed("energy_speed_ratio", energy_speed_ratio, 0.0, 10.0);
}

const char* toString(Mode m) { return m == Mode::hap ? "hap" : "full_tree"; }
const char* toString(HazardMode m) { return m == HazardMode::hard ? "hard" : "soft"; }
const char* toString(DecideOn m) { return m == DecideOn::root_change ? "root_change" : "arrival"; }
const char* toString(CostModelKind m) { return m == CostModelKind::paper ? "paper" : "code"; }
const char* toString(SectorRule m) {
  return m == SectorRule::paper_round ? "paper_round" : "code_ceil";
}

namespace {
template <class E, std::size_t N>
bool parseEnum(const std::string& s, E& out, const E (&values)[N]) {
  for (E v : values)
    if (s == toString(v)) {
      out = v;
      return true;
    }
  return false;
}
}  // namespace

bool parse(const std::string& s, Mode& out) {
  return parseEnum(s, out, {Mode::hap, Mode::full_tree});
}
bool parse(const std::string& s, HazardMode& out) {
  return parseEnum(s, out, {HazardMode::hard, HazardMode::soft});
}
bool parse(const std::string& s, DecideOn& out) {
  return parseEnum(s, out, {DecideOn::root_change, DecideOn::arrival});
}
bool parse(const std::string& s, CostModelKind& out) {
  return parseEnum(s, out, {CostModelKind::paper, CostModelKind::code});
}
bool parse(const std::string& s, SectorRule& out) {
  return parseEnum(s, out, {SectorRule::paper_round, SectorRule::code_ceil});
}

}  // namespace hapsim::planner
