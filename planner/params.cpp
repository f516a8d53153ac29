#include "planner/params.h"

#include <cmath>
#include <limits>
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
FieldRange closed(double lo, double hi) { return {lo, hi, false, false}; }
FieldRange openLo(double lo, double hi) { return {lo, hi, true, false}; }

template <class P>
ParamField<P> num(const char* name, double P::*m, const char* unit, FieldRange valid,
                  double read_lo, double read_hi, const char* doc, unsigned flags = 0) {
  ParamField<P> f;
  f.name = name;
  f.kind = FieldKind::number;
  f.number = m;
  f.unit = unit;
  f.valid = valid;
  f.read_lo = read_lo;
  f.read_hi = read_hi;
  f.doc = doc;
  f.flags = flags;
  return f;
}

template <class P>
ParamField<P> integer(const char* name, int P::*m, const char* unit, FieldRange valid,
                      const char* doc, unsigned flags = 0) {
  ParamField<P> f;
  f.name = name;
  f.kind = FieldKind::integer;
  f.integer = m;
  f.unit = unit;
  f.valid = valid;
  f.read_lo = valid.lo;  // the reader's integer range is the valid one
  f.read_hi = valid.hi;
  f.doc = doc;
  f.flags = flags;
  return f;
}

template <class P>
ParamField<P> boolean(const char* name, bool P::*m, const char* doc, unsigned flags = 0) {
  ParamField<P> f;
  f.name = name;
  f.kind = FieldKind::boolean;
  f.boolean = m;
  f.doc = doc;
  f.flags = flags;
  return f;
}

template <class P, class E, E P::*M>
ParamField<P> choice(const char* name, const char* choices, const char* doc) {
  ParamField<P> f;
  f.name = name;
  f.kind = FieldKind::choice;
  f.get_choice = [](const P& p) { return toString(p.*M); };
  f.set_choice = [](P& p, const std::string& s) { return parse(s, p.*M); };
  f.choices = choices;
  f.doc = doc;
  return f;
}

using H = HapParams;
using F = FollowerParams;
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

const std::vector<ParamField<HapParams>>& hapFields() {
  static const std::vector<ParamField<H>> table = [] {
    FieldRange from_step = closed(0.0, 20.0);  // [step, 20]
    from_step.lo_field = "step";
    FieldRange to_step = openLo(0.0, 0.0);  // (0, step]
    to_step.hi_field = "step";
    FieldRange from_spacing = closed(0.0, 20.0);  // [graph_vertex_spacing, 20]
    from_spacing.lo_field = "graph_vertex_spacing";
    return std::vector<ParamField<H>>{
        choice<H, Mode, &H::mode>("mode", "hap, full_tree", "Full Tree = no window prune"),
        num("window_size", &H::window_size, "m", closed(1, 500), 0, 1000,
            "W = H; matches the 12 m elevation map"),
        num("step", &H::step, "m", openLo(0, 10), 0, 100,
            "ε, the code's epsilon; about half the robot length"),
        num("neighbor_radius", &H::neighbor_radius, "m", from_step, 0, 100,
            "RRT* radius, a little over 2 steps"),
        num("min_node_distance", &H::min_node_distance, "m", to_step, 0, 100,
            "bounds the density: ~600 nodes per window"),
        num("goal_bias", &H::goal_bias, "", FieldRange{0, 1, false, true}, 0, 1,
            "reach the goal quickly once it is in the window"),
        integer("sample_retries", &H::sample_retries, "count", closed(0, 1000),
                "cap on redraws (the code has none)"),
        num("slope_max", &H::slope_max, "", openLo(0, 100), 0, 100,
            "α: tan 20°, the code's launch value, below the robot's 30° limit", kFieldDegreeAlias),
        num("slope_sum_max", &H::slope_sum_max, "", FieldRange{0, kInf, true, false}, 0, kInf,
            "β: mean |ℓ| 0.3 (~17°) over 8 segments; inf = off", kFieldInfString),
        integer("meta_segments", &H::meta_segments, "count", closed(1, 1024),
                "n: 6 cm spacing on a 0.5 m step, finer than the map"),
        num("meta_segment_length", &H::meta_segment_length, "m", closed(0, 10), 0, 10,
            "> 0: n = ceil(L / length) instead"),
        num("footprint_half_width", &H::footprint_half_width, "m", closed(0, 5), 0, 5,
            "strip check for the 0.7 m wide robot (0.35 + 0.15 margin); 0 = the paper's line"),
        num("node_clearance_ahead", &H::node_clearance_ahead, "m", closed(0, 5), 0, 5,
            "the path's end keeps half the body on known feasible ground; 0 = off",
            kFieldNotInJson),
        boolean("goal_end_untrimmed", &H::goal_end_untrimmed,
                "a goal path ending within half the tolerance keeps its end"),
        num("turn_clearance_radius", &H::turn_clearance_radius, "m", closed(0, 5), 0, 5,
            "a node's disc for a turn on the spot; 0 = off, the default", kFieldNotInJson),
        num("body_length", &H::body_length, "m", closed(0, 10), 0, 10,
            "the chassis must clear the ground under it over this length; 0 = off"),
        num("body_wheelbase", &H::body_wheelbase, "m", openLo(0, 10), 0, 10,
            "front-rear axle distance (the Scout's)"),
        num("body_track", &H::body_track, "m", closed(0, 10), 0, 10,
            "left-right wheel distance (the Scout's)"),
        num("body_wheel_radius", &H::body_wheel_radius, "m", openLo(0, 2), 0, 2,
            "wheels rest on the map as circles (the Scout's)"),
        num("body_clearance", &H::body_clearance, "m", openLo(0, 2), 0, 2,
            "chassis underside above the wheels' contact plane (the Scout's)"),
        boolean("unknown_is_infeasible", &H::unknown_is_infeasible,
                "never plan through unseen cells"),
        integer("saturation_sectors", &H::saturation_sectors, "count", closed(1, 8),
                "N_s: the code's default yaml (thre 2 + 1)"),
        choice<H, SectorRule, &H::sector_rule>("sector_rule", "paper_round, code_ceil",
                                               "Eq. 5 literally"),
        boolean("saturate_leaves_only", &H::saturate_leaves_only,
                "the paper does not restrict; code: true"),
        choice<H, HazardMode, &H::hazard_mode>("hazard_mode", "hard, soft",
                                               "the paper's bubbles; soft = the code"),
        num("hazard_radius", &H::hazard_radius, "m", openLo(0, 10), 0, 10,
            "the paper's extension radius = step"),
        num("soft_hazard_radius", &H::soft_hazard_radius, "m", openLo(0, 10), 0, 10,
            "the code's constant"),
        num("soft_max_penalty", &H::soft_max_penalty, "", closed(1, 1e6), 0, 1e6,
            "the code's penalty curve"),
        num("soft_regression", &H::soft_regression, "", closed(0, 1e6), 0, 1e6,
            "the code's penalty curve"),
        num("frontier_radius", &H::frontier_radius, "m", openLo(0, 10), 0, 10,
            "the code's information radius"),
        num("frontier_known_max", &H::frontier_known_max, "", closed(0, 1), 0, 1,
            "δ: the code's 1 - informationThre"),
        boolean("frontier_seen_memory", &H::frontier_seen_memory,
                "∇ counts cells seen before, now out of the window, as known"),
        boolean("frontier_readable", &H::frontier_readable,
                "∇ counts a cell as known only with its four neighbours known"),
        boolean("frontier_skip_drops", &H::frontier_skip_drops,
                "a leaf beside ground lower than α allows is no candidate"),
        integer("min_local_candidates", &H::min_local_candidates, "count", closed(1, 100000),
                "n_δ: enough local candidates; 1 = the code"),
        boolean("few_local_by_global_cost", &H::few_local_by_global_cost,
                "fewer than n_δ: a local candidate Cost^G ranks first stays"),
        boolean("keep_explored_subgoal", &H::keep_explored_subgoal,
                "a local subgoal seen round stays a choice until reached"),
        num("visited_radius", &H::visited_radius, "m", closed(0, 100), 0, 100,
            "do not revisit reached subgoals (hole borders stay frontiers)"),
        num("fallback_known_max", &H::fallback_known_max, "", closed(0, 1), 0, 1,
            "last resort: a leaf with ∇ up to this; ≤ δ = off"),
        choice<H, CostModelKind, &H::cost_model>("cost_model", "paper, code", "Eq. 8-9"),
        num("cost_w_length", &H::cost_w_length, "", closed(0, 1e6), 0, 1e6,
            "α of Cost^T: equal weights"),
        num("cost_w_gradient", &H::cost_w_gradient, "", closed(0, 1e6), 0, 1e6,
            "β of Cost^T: equal weights"),
        num("cost_lambda", &H::cost_lambda, "", closed(0, 100), 0, 100,
            "λ: the literal sign favours turning, so off by default"),
        choice<H, DecideOn, &H::decide_on>("decide_on", "root_change, arrival",
                                           "Alg. 2; arrival = the code"),
        num("subgoal_switch_margin", &H::subgoal_switch_margin, "m", closed(0, 1e6), 0, 100,
            "hysteresis of a re-decision; 0 = the paper's plain argmin"),
        num("root_change_distance", &H::root_change_distance, "m", openLo(0, 10), 0, 10,
            "one step of travel"),
        num("subgoal_tolerance", &H::subgoal_tolerance, "m", openLo(0, 10), 0, 10,
            "the code's goalTolerance"),
        num("goal_tolerance", &H::goal_tolerance, "m", openLo(0, 10), 0, 10,
            "the scenario's goal_tolerance", kFieldNotInLua),
        integer("no_frontier_patience", &H::no_frontier_patience, "ticks", closed(1, 1e9),
                "10 s at 10 Hz before unreachable"),
        integer("progress_patience", &H::progress_patience, "ticks", closed(0, 1e9),
                "150 s without progress before unreachable; 0 = never", kFieldNotInJson),
        num("progress_min_distance", &H::progress_min_distance, "m", openLo(0, 100), 0, 100,
            "what counts as progress towards the goal", kFieldNotInJson),
        num("progress_new_ground", &H::progress_new_ground, "m", openLo(0, 100), 0, 100,
            "what counts as new ground", kFieldNotInJson),
        num("goal_island_radius", &H::goal_island_radius, "m", closed(0, 50), 0, 50,
            "an unseen goal walled in and seen round from this near is unreachable; 0 = never",
            kFieldNotInJson),
        num("goal_island_view_min", &H::goal_island_view_min, "m", closed(0, 50), 0, 50,
            "nearer poses are in the LiDAR's blind zone", kFieldNotInJson),
        integer("stall_patience", &H::stall_patience, "ticks", closed(0, 1e9),
                "standing still this long with a path marks a hazard ahead; 0 = never",
                kFieldNotInJson),
        num("stall_distance", &H::stall_distance, "m", openLo(0, 10), 0, 10,
            "what counts as moving for stall_patience", kFieldNotInJson),
        num("graph_vertex_spacing", &H::graph_vertex_spacing, "m", openLo(0, 10), 0, 10,
            "keeps the graph sparse (~4 vertices per metre driven)"),
        boolean("graph_keeps_branch_links", &H::graph_keeps_branch_links,
                "a branch node whose merge link fails gets its own vertex"),
        num("graph_edge_radius", &H::graph_edge_radius, "m", from_spacing, 0, 20,
            "twice the spacing"),
        boolean("shortcut_path", &H::shortcut_path, "straighten the tree's zig-zag"),
        integer("smooth_passes", &H::smooth_passes, "count", closed(0, 8), "corner cuts"),
    };
  }();
  return table;
}

const std::vector<ParamField<FollowerParams>>& followerFields() {
  static const std::vector<ParamField<F>> table{
      num("max_speed", &F::max_speed, "m/s", openLo(0, 10), 0, 10, "cruise speed"),
      num("max_accel", &F::max_accel, "m/s^2", openLo(0, 20), 0, 20,
          "a speed step flips the vehicle: ramp it"),
      num("max_decel", &F::max_decel, "m/s^2", openLo(0, 20), 0, 20, "slow-down limit"),
      num("max_yaw_rate", &F::max_yaw_rate, "rad/s", openLo(0, 10), 0, 10, "turn-rate limit"),
      num("max_yaw_accel", &F::max_yaw_accel, "rad/s^2", openLo(0, 100), 0, 100,
          "turn-rate change limit"),
      num("lookahead_min", &F::lookahead_min, "m", openLo(0, 10), 0, 10,
          "look-ahead = lookahead_min + lookahead_gain * v"),
      num("lookahead_gain", &F::lookahead_gain, "s", closed(0, 10), 0, 10,
          "look-ahead growth with speed"),
      num("max_lat_accel", &F::max_lat_accel, "m/s^2", openLo(0, 20), 0, 20,
          "lateral acceleration limit of the curvature slow-down"),
      num("slope_full_slow", &F::slope_full_slow, "", openLo(0, 100), 0, 100,
          "slope at which speed falls to slope_speed_min_ratio of max_speed", kFieldDegreeAlias),
      num("slope_speed_min_ratio", &F::slope_speed_min_ratio, "", openLo(0, 1), 0, 1,
          "lowest speed fraction on the steepest slope"),
      num("rotate_in_place_angle", &F::rotate_in_place_angle, "rad", openLo(0, kPi), 0, kPi,
          "heading error above which the robot turns in place (until below half)"),
      num("stop_distance", &F::stop_distance, "m", openLo(0, 10), 0, 10,
          "distance to the path end counted as arrived"),
      num("turn_check_radius", &F::turn_check_radius, "m", closed(0, 5), 0, 5,
          "disc that must be known before a turn on the spot; 0 = never checked", kFieldNotInJson),
      num("reverse_speed", &F::reverse_speed, "m/s", openLo(0, 10), 0, 10,
          "backing-up speed where that disc is not known", kFieldNotInJson),
      num("max_reverse", &F::max_reverse, "m", closed(0, 10), 0, 10,
          "most backing up per turn; then it turns anyway", kFieldNotInJson),
      boolean("sweep_check", &F::sweep_check,
              "the driven arc must pass the planner's edge check too; off (Hazards)",
              kFieldNotInJson),
      num("energy_speed_ratio", &F::energy_speed_ratio, "", closed(0, 10), 0, 10,
          "speed cap as a fraction of the energy-stability speed; 0 = off", kFieldNotInJson),
      boolean("stop_before_unseen", &F::stop_before_unseen,
              "speed held to stop short of unknown ground on the path ahead (Hazards)",
              kFieldNotInJson),
      boolean("stop_before_body_contact", &F::stop_before_body_contact,
              "speed held to stop short of where the body would touch the ground (Hazards)"),
      num("max_corner_cut", &F::max_corner_cut, "m", closed(0, 1), 0, 1,
          "the chord to the look-ahead point stays this close to the path; 0 = off",
          kFieldNotInJson),
  };
  return table;
}

template <class P>
void validateFields(const std::vector<ParamField<P>>& table, const P& p) {
  for (const ParamField<P>& f : table) {
    if (f.kind != FieldKind::number && f.kind != FieldKind::integer) continue;
    const FieldRange& r = f.valid;
    const double lo = r.lo_field ? findField(table, r.lo_field)->value(p) : r.lo;
    const double hi = r.hi_field ? findField(table, r.hi_field)->value(p) : r.hi;
    range(f.name, f.value(p), lo, r.lo_open, hi, r.hi_open);
  }
}
template void validateFields(const std::vector<ParamField<HapParams>>&, const HapParams&);
template void validateFields(const std::vector<ParamField<FollowerParams>>&, const FollowerParams&);

void HapParams::validate() const { validateFields(hapFields(), *this); }
void FollowerParams::validate() const { validateFields(followerFields(), *this); }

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
