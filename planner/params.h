#pragma once
// planner::HapParams: every parameter of the History-Aware Planner in one place.
//
// Each field: unit, default, valid range and a one-line reason. Names are ours (docs/planner.md,
// not the authors' yaml: their alpha/beta/Gamma are sampling thresholds, not the paper's α/β).
// validate() throws std::invalid_argument with one line naming the field, the value and the range.
// hapFields() / followerFields() below are the tables of name, unit, range and reason that
// validation, the Lua schema, JSON and docs/ follow; the comments here say the why at length.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "planner/geometry.h"

namespace hapsim::planner {

/// HAP (sliding-window tree + history graph) or the paper's Full Tree baseline (no window prune).
enum class Mode : std::uint8_t { hap, full_tree };
/// Hazard bubbles as hard constraints (paper) or as a soft cost penalty (authors' code).
enum class HazardMode : std::uint8_t { hard, soft };
/// When subgoals are re-decided: at every root change (paper Alg. 2) or only on arrival (code).
enum class DecideOn : std::uint8_t { root_change, arrival };
/// Subgoal cost functions: the paper's Eq. 8-9 or the authors' code formulas (docs/planner.md
/// "Paper vs authors' code").
enum class CostModelKind : std::uint8_t { paper, code };

/// Iteration budgets for one tick (counts, never seconds: the core has no clock).
struct Budget {
  int iterations = 100;     ///< sampling iterations (accepted or not), [0, 1e6]
  int rewire_random = 100;  ///< pops of the rewire-from-random queue, [0, 1e6]
  int rewire_root = 100;    ///< pops of the rewire-from-root sweep queue, [0, 1e6]
};

/// All HAP parameters. Defaults are the ones used by the scenarios unless a scenario overrides.
struct HapParams {
  // --- mode and window ---
  /// hap or full_tree. Full Tree: the same planner with the window prune switched off.
  Mode mode = Mode::hap;
  /// W = H of the sliding window around the robot (m), [1, 500]. Matches the 12 m elevation map;
  /// sampling uses the window clipped to the map, pruning uses the window alone.
  double window_size = 12.0;

  // --- HD-RRT growth (Alg. 1) ---
  /// Steer step ε (m), (0, 10]. Authors' `epsilon`; about half the robot length.
  double step = 0.5;
  /// RRT* choose-parent and rewire radius (m), [step, 20]. A little over 2 steps.
  double neighbor_radius = 1.0;
  /// No two tree nodes closer than this (m), (0, step]. Bounds the density: ~600 nodes per window.
  double min_node_distance = 0.4;
  /// Probability of sampling the goal when it lies in the sampling area, [0, 1).
  double goal_bias = 0.05;
  /// Redraws of a sample that lands too close to a node or in a bubble, [0, 1000].
  int sample_retries = 4;

  // --- feasibility (Eq. 3-4) ---
  /// α: max gradability ℓ = |Δh|/Δl of any meta-segment (ratio), (0, 100]. tan 20° = 0.364: the
  /// authors' launch value, below the robot's 30° climbing limit.
  double slope_max = 0.36397023426620234;
  /// β: max Σℓ over the meta-segments of one edge, (0, inf]; inf turns it off. 2.4 with 8
  /// segments = a mean |ℓ| of 0.3 (~17°): rejects edges that are bumpy or steep on average.
  double slope_sum_max = 2.4;
  /// n: meta-segments per tree edge, [1, 1024]. 8 over a 0.5 m step samples every ~6 cm, finer
  /// than the 0.1 m map, so a one-cell wall cannot slip between samples.
  int meta_segments = 8;
  /// If > 0, meta-segment length (m) instead of a fixed count: n = ceil(L / length), [0, 10].
  double meta_segment_length = 0.0;
  /// Half width (m) of the strip an edge is checked on, [0, 5]: the centre line and two parallel
  /// lines this far to each side. The paper checks a line (a mass point); the 0.7 m wide robot
  /// is not one, and a line check lets paths graze wall corners. 0.5 = the Scout's half width
  /// (0.35) + 0.15 for path-following error: at 0.3 the closed loop drove into trees in the
  /// forest, at 0.4 it clipped a rock edge (34° pitch). 0 = the paper's line.
  double footprint_half_width = 0.5;
  /// Length (m) of the strip that must be known and feasible ahead of the path's end, in the
  /// heading of its last leg, [0, 5]; 0 = off (the paper). The robot stops there with half its
  /// body ahead (0.465 m for the Scout): a frontier leaf or the goal may lie right at a
  /// drop-off's rim, its edge's strip fine up to the rim, and the front half of the body would
  /// stand over the drop. The end moves back along the last leg until the strip fits.
  double node_clearance_ahead = 0.5;
  /// A path to the goal that ends within half of goal_tolerance of it keeps its end: the robot
  /// arrives with its centre at least half the tolerance short of that end, so the trim above
  /// would only move the end out of reach (a goal on a crest, with unseen ground just beyond).
  /// Where the leg on to the goal fails, a leg that stops half the tolerance short of it is tried.
  /// false = neither: trimmed like any other path's end.
  bool goal_end_untrimmed = true;
  /// Radius (m) of the disc around every new tree node that must be no steeper than α from the
  /// node outward, [0, 5]; 0 = off (the paper, and the default). Turning on the spot, the
  /// 0.93 x 0.70 m Scout sweeps a disc of its half diagonal (0.58 m), wider than the strip. On
  /// by default (0.6) it kept nodes off the rocks and trunks of the forest so widely that the
  /// robustness sweep's forest pairs fell from 30/30 to 1/30 (no candidate left): off until a
  /// disc check that costs the forest nothing exists (docs/planner.md "Hazards").
  double turn_clearance_radius = 0.0;
  /// The body over the ground (0 = off): at stations along an edge, the vehicle stands with its
  /// wheels (circles of body_wheel_radius on the two tracks, body_wheelbase apart) resting on the
  /// map, and the chassis' underside, body_clearance above the wheels' contact plane, must clear
  /// every height under the centre line over body_length. α judges the ground's slope as if the
  /// robot were a point: a ditch 0.25 m deep and 0.7 m wide has 30-35° sides that pass α (35°),
  /// yet the body is longer than the ditch, and with its front wheels on the floor its bumper
  /// runs into the far side (the Mars yard's dry channel: nose down at 29-42°, tipped). A rock
  /// between the wheels (high centring) fails the same test. Unknown samples are not judged.
  /// Off by default (0): on, the Mars yard tipped more, not less (docs/planner.md "Hazards").
  /// The other four default to the Scout 2.0 (0.498 m wheelbase, 0.582 m track, 0.165 m wheels,
  /// 0.135 m clearance); the Scout's body_length is 0.93. Set them for another vehicle.
  double body_length = 0.0;
  double body_wheelbase = 0.498;
  double body_track = 0.582;
  double body_wheel_radius = 0.165;
  double body_clearance = 0.135;
  /// Edges that touch an unknown (NaN) cell are infeasible. The paper is silent; off = the code.
  bool unknown_is_infeasible = true;

  // --- saturated nodes and hazards (Eq. 5) ---
  /// N_s: failed sectors (of 8) that saturate a node, [1, 8]. The code's default yaml gives 3.
  int saturation_sectors = 3;
  /// Sector index rule: the paper's rounding or the code's half-open intervals.
  SectorRule sector_rule = SectorRule::paper_round;
  /// Only leaves may saturate (the authors' code). The paper has no such restriction.
  bool saturate_leaves_only = false;
  /// Hard bubbles (paper) or the code's soft penalty.
  HazardMode hazard_mode = HazardMode::hard;
  /// Bubble radius around a saturated node (m), (0, 10]: the paper's "extension radius" = step.
  double hazard_radius = 0.5;
  /// Soft mode: penalty radius (m), (0, 10]. The code's compile-time 0.8 m.
  double soft_hazard_radius = 0.8;
  /// Soft mode: penalty curve (max_penalty - 1) / (1 + regression * e^d) + 1, the code's 10 and 5.
  double soft_max_penalty = 10.0;
  double soft_regression = 5.0;

  // --- candidate target nodes (Eq. 6-7) ---
  /// Circle radius for ∇ = known area / circle area (m), (0, 10]. The code's 1.0 m.
  double frontier_radius = 1.0;
  /// δ: a leaf is a candidate while ∇ ≤ δ, [0, 1]. The code's 1 - informationThre = 0.7.
  double frontier_known_max = 0.7;
  /// ∇ counts a cell the window no longer holds as known if the map ever had it known (the
  /// planner keeps one bit per cell it has seen, SeenMask): the window forgets the ground it
  /// leaves, and without the memory a leaf at its edge over ground explored earlier is a
  /// frontier again. false = ∇ on the window alone (the paper).
  bool frontier_seen_memory = true;
  /// ∇ counts a cell as known only where the map can be read round it: the cell and its four
  /// neighbours known (or seen). An edge reads heights bilinearly, NaN beside any unknown cell,
  /// so ground seen in the LiDAR's rings at range or speckled beside shadows is known cell by
  /// cell yet no edge crosses it: leaves at the edge of the ground the tree can use read it as
  /// known and none is a candidate. false = every known cell counts (the paper), the default:
  /// the hazard suite reaches more with it, but the rims of pits and holes whose floor lies in
  /// shadow become frontiers, and the robot, sent there, tips more (docs/planner.md).
  bool frontier_readable = false;
  /// A leaf within frontier_radius of known ground lower than it by more than α times the
  /// distance stands at a drop-off's rim: the unknown beside it is the drop's shadow or ground
  /// beyond the drop, which no edge reaches from here, so it is no candidate (nor the last
  /// resort's). false = ∇ alone decides (the paper).
  bool frontier_skip_drops = false;
  /// n_δ: use local subgoals only if there are at least this many, [1, 100000].
  int min_local_candidates = 2;
  /// With fewer than n_δ local candidates, a local one that Cost^G itself ranks above every
  /// global candidate stays the subgoal: a last frontier leaf just short of the goal is not
  /// traded for a vertex far behind. false = the paper's rule (global whatever the costs).
  bool few_local_by_global_cost = true;
  /// A local subgoal the robot is driving to stays among the choices when the tree redecides
  /// (decide_on root_change) though it is no longer a candidate because the robot now sees
  /// round it (∇ > δ): it is kept unless a candidate beats it by subgoal_switch_margin, and so is
  /// not traded for a worse candidate far away in the tick before the tree's new leaves at the
  /// edge of the known ground are candidates. It is no frontier: n_δ and Cost^G count the live
  /// candidates only. false = only live candidates (the paper), the default: with
  /// frontier_seen_memory the hazard suite reads worse with it (docs/planner.md).
  bool keep_explored_subgoal = false;
  /// Candidates within this distance (m) of a reached subgoal are skipped, [0, 100] (the code's
  /// closeList, with its bug fixed: excluded from the argmin too). Stops revisiting hole borders.
  double visited_radius = 1.0;
  /// Last resort before unreachable: after no_frontier_patience / 2 ticks without a subgoal, a
  /// leaf whose ∇ is at most this (but above δ) may be the local subgoal, [0, 1]; ≤ δ = off. At
  /// a crest or along a shadow the tree cannot grow onto the unseen ground (an edge over
  /// unknown cells fails), so its last leaves stand a little inside the known ground and their
  /// ∇ stays just above δ: without this the robot said unreachable 2 m below a crest it had
  /// only to drive onto. Reached leaves join the visited list, so the last resort ends.
  double fallback_known_max = 0.9;

  // --- subgoal costs (Eq. 8-9) ---
  CostModelKind cost_model = CostModelKind::paper;
  /// α in Cost^T: weight of the normalised branch length, [0, 1e6].
  double cost_w_length = 1.0;
  /// β in Cost^T: weight of the normalised branch gradient, [0, 1e6].
  double cost_w_gradient = 1.0;
  /// λ in Cost^T's e^(-λΥ), [0, 100]. Literal sign (it favours turning branches), so default 0.
  double cost_lambda = 0.0;

  // --- decision making (Alg. 2) ---
  DecideOn decide_on = DecideOn::root_change;
  /// Hysteresis (cost units, m for Cost^T) for a re-decision at a root change: the current local
  /// subgoal is kept while it is still a candidate and costs at most this much more than the
  /// best, [0, 1e6]. 0 = the paper's plain argmin (it can flip between near-equal candidates).
  double subgoal_switch_margin = 1.0;
  /// Robot distance from the root (m) that triggers a root change ("IsRobotMove"), (0, 10].
  double root_change_distance = 0.5;
  /// Arrival radius for a subgoal (m), (0, 10].
  double subgoal_tolerance = 0.5;
  /// Arrival radius for the final goal (m), (0, 10].
  double goal_tolerance = 0.5;
  /// Consecutive no_frontier ticks before the planner reports unreachable, [1, 1e9].
  int no_frontier_patience = 100;
  /// Ticks without progress before the planner reports unreachable, [0, 1e9]; 0 = never.
  /// Progress is the robot's closest approach to the goal shrinking by progress_min_distance, or
  /// the robot reaching new ground: farther than progress_new_ground from everywhere it has
  /// been (backing out of a dead end is progress). Below a pit wall or at a goal ringed by
  /// cliffs there are always frontiers (the rim, the ramps): without a budget the robot explores
  /// them until the run's time limit. 1500 = 150 s at 10 Hz.
  int progress_patience = 1500;
  /// What counts as progress towards the goal (m), (0, 100].
  double progress_min_distance = 1.0;
  /// What counts as new ground (m), (0, 100].
  double progress_new_ground = 3.0;
  /// A goal on ground never seen, in an island of unseen ground walled by seen ground within
  /// this distance of it (m), that the robot has had in view from every side (no 90° arc round
  /// the goal without a pose between goal_island_view_min and this distance from it), is
  /// unreachable (reason goal_unseen), [0, 50]; 0 = never. HAP grows only onto seen ground, so
  /// no frontier can lead onto ground that stayed unseen from all round it: a pit's floor in
  /// the shadow of its walls, the inside of a ring wall.
  double goal_island_radius = 5.0;
  /// Poses nearer the goal than this (m) do not count as having it in view, [0, 50]: the
  /// LiDAR's blind zone round the robot.
  double goal_island_view_min = 2.0;
  /// Ticks the robot may stay within stall_distance of one spot while it has a path to drive
  /// before the ground ahead of it counts as a hazard, [0, 1e9]; 0 = never. A slope the map
  /// allows (α) may still be one the vehicle cannot climb from a standstill, or a turn on it may
  /// slide: the robot then rocks in place until the run ends stuck. A failed drive is an edge
  /// that failed in execution: a hazard bubble on the path, hazard_radius beyond the robot, makes
  /// the planner route round it. A turn on the spot that sweeps the strip's sides by
  /// stall_distance (stall_distance / footprint_half_width rad) counts as moving. 60 = 6 s at
  /// 10 Hz, longer than a half turn on the spot (docs/planner.md, Hazards).
  int stall_patience = 60;
  /// How far the robot must get from where it stood to count as moving (m), (0, 10]: a robot
  /// rocking on a slope it cannot climb moves back and forth by about 0.2 m.
  double stall_distance = 0.3;

  // --- history graph (§IV-B) ---
  /// A new vertex closer than this to an existing one is merged into it (m), (0, 10].
  double graph_vertex_spacing = 1.5;
  /// A candidate's branch joins the graph node by node, each merged into a vertex nearby. Where
  /// the straight link to that vertex fails (it crosses a ring gap the branch threads), the
  /// branch's nodes since its last vertex get vertices of their own, linked by their tree edges;
  /// otherwise the frontier vertex could be left with no edge, out of global mode's reach.
  /// false = merge and stop there.
  bool graph_keeps_branch_links = true;
  /// Vertices closer than this try an edge (m), [graph_vertex_spacing, 20].
  double graph_edge_radius = 3.0;

  // --- path post-processing ---
  /// Shortcut the waypoint path where a straight edge stays feasible.
  bool shortcut_path = true;
  /// Corner-cutting passes after the shortcut, each kept only where feasible, [0, 8].
  int smooth_passes = 2;

  /// Throws std::invalid_argument("<field> = <value>: expected <range>") on the first bad field.
  void validate() const;
};

/// tan(deg): a slope ratio from an angle in degrees.
inline double slopeFromDeg(double deg) { return std::tan(degToRad(deg)); }

/// Parameters of the path follower (pure pursuit for skid steer).
struct FollowerParams {
  /// Cruise speed (m/s), (0, 10].
  double max_speed = 1.0;
  /// Speed-up limit (m/s²), (0, 20]. A speed step flips the vehicle (physics notes): ramp it.
  double max_accel = 0.5;
  /// Slow-down limit (m/s²), (0, 20].
  double max_decel = 1.0;
  /// Turn-rate limit (rad/s), (0, 10].
  double max_yaw_rate = 1.0;
  /// Turn-rate change limit (rad/s²), (0, 100].
  double max_yaw_accel = 3.0;
  /// Look-ahead distance = lookahead_min + lookahead_gain * v (m, s), (0, 10] and [0, 10].
  double lookahead_min = 0.6;
  double lookahead_gain = 0.5;
  /// Lateral acceleration limit for the curvature slow-down (m/s²), (0, 20].
  double max_lat_accel = 0.6;
  /// Slope (ratio) at which speed falls to slope_speed_min_ratio of max_speed, (0, 100].
  double slope_full_slow = 0.36397023426620234;
  /// Lowest speed fraction on the steepest slope, (0, 1].
  double slope_speed_min_ratio = 0.4;
  /// Heading error (rad) above which the robot turns in place, (0, pi]; the in-place turn goes on
  /// until the error is below half of this (hysteresis).
  double rotate_in_place_angle = 1.0;
  /// Distance to the path end (m) counted as arrived: stop, (0, 10].
  double stop_distance = 0.1;
  /// Before turning on the spot, the disc of this radius (m) around the robot must be known on
  /// the map, [0, 5]; 0 = never checked. The turning body sweeps its half diagonal (0.58 m for
  /// the Scout); an unknown cell there may be the unseen side of a drop-off.
  double turn_check_radius = 0.6;
  /// Where that disc is not known, the robot first backs straight up at this speed (m/s),
  /// (0, 10], over ground it has just driven on ...
  double reverse_speed = 0.2;
  /// ... for at most this far per turn (m), [0, 10]; then it turns anyway.
  double max_reverse = 1.0;
  /// With the planner's edge check (Follower::setEdgeCheck), the arc the follower drives must
  /// pass it too: pure pursuit cuts inside the path's corners, and beside a pit that puts a wheel
  /// over the rim though every path edge passed. The arc to the look-ahead point is checked chord
  /// by chord; where it fails, the look-ahead is halved (twice) until an arc passes, else the arc
  /// stays as it was. false (the default) = the arc as pure pursuit makes it: on, the hazard
  /// suite's pit-corner falls went, but the robustness sweep fell from 53/60 to 48/60 (more
  /// `stuck` on hills slopes), not yet diagnosed (docs/planner.md "Hazards").
  bool sweep_check = false;
  /// With the vehicle's tip geometry (Follower::setTipGeometry) and its attitude, speed is held
  /// to this fraction of the energy-stability speed: the speed whose kinetic energy equals the
  /// least energy that would tip the vehicle over one of its four support edges as it stands now
  /// (Messuri and Klein's energy stability margin). Nose down on a slope, or rolled on a side
  /// slope, that speed falls, and with it what a sudden stop can throw over an edge. [0, 10];
  /// 0 = off. At 1 the Scout keeps its 1 m/s cruise up to about 13 deg nose down.
  double energy_speed_ratio = 1.0;
  /// With a map, speed is held so the robot can stop (at max_decel) with its front wheels short
  /// of the first unknown cell on the path ahead. The planner checked the path's tree edges on
  /// the map as it was when they grew; ground that was seen then and is not now (a ditch whose
  /// floor a far scan bridged and the near one leaves in shadow) has never been checked on what
  /// the sensors see now. The front wheels lie TipGeometry::front_lever ahead of the centre (0
  /// without the tip geometry). false = off.
  bool stop_before_unseen = true;
  /// With a map and the planner's edge check (HapParams::body_length > 0), speed is held so the
  /// robot can stop before the first place on the path ahead where its body would touch the
  /// ground on the map the sensors hold now (planner::checkBody): the same old tree edges, now
  /// seen to cross a ditch narrower than the body. Where the body check fails already where the
  /// robot stands, nothing is held (it must be able to drive out). false = off.
  bool stop_before_body_contact = true;
  /// How far (m) the body may cut inside the path's corners, [0, 1]; 0 = off (pure pursuit as
  /// it is). Pure pursuit drives the chord to the look-ahead point, and at a corner that chord
  /// leaves the strip the path's legs were checked on (HapParams::footprint_half_width = the
  /// body's half width + 0.15 m for following error): beside a pit's corner a wheel went over
  /// the rim. The look-ahead point is pulled back along the path until the chord stays within
  /// this distance of it (or of the robot's own offset from the path, where that is larger).
  double max_corner_cut = 0.15;

  void validate() const;
};

/// What a field holds: a double, an int, a bool or one of the enums above (by its name).
enum class FieldKind : std::uint8_t { number, integer, boolean, choice };

/// An interval with open or closed ends. An end named by `lo_field` / `hi_field` is that
/// field's value ("[step, 20]"); `lo` / `hi` are then unused.
struct FieldRange {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;
  bool hi_open = false;
  const char* lo_field = nullptr;
  const char* hi_field = nullptr;
};

/// Exceptions to a row's ordinary reading and writing, each handled where the row is used.
enum FieldFlag : unsigned {
  kFieldNotInLua = 1u,     ///< not a key of the Lua table (goal_tolerance: the scenario's)
  kFieldNotInJson = 2u,    ///< left out of result.json's planner block (as before the table)
  kFieldInfString = 4u,    ///< Lua takes the string "inf", JSON writes infinity as "inf"
  kFieldDegreeAlias = 8u,  ///< Lua also takes <name>_deg in [0, 89] deg, stored as its tangent
};

/// One parameter of P: the one place its name, member, unit, range and reason are written.
/// validate(), the Lua schema (scenarios/planner_schema.cpp), the JSON writer
/// (scenarios/json_io.cpp) and docs/planner.md's tables follow these rows.
template <class P>
struct ParamField {
  const char* name = "";
  FieldKind kind = FieldKind::number;
  double P::*number = nullptr;  ///< kind number
  int P::*integer = nullptr;    ///< kind integer
  bool P::*boolean = nullptr;   ///< kind boolean
  /// kind choice: the value's name, and parse() of a name (false if unknown)
  const char* (*get_choice)(const P&) = nullptr;
  bool (*set_choice)(P&, const std::string&) = nullptr;
  const char* choices = "";  ///< kind choice: the names, ", "-separated, as errors list them
  const char* unit = "";     ///< as errors write it ("m/s^2"); "" for ratios and counts
  FieldRange valid;          ///< what validate() accepts (numbers and integers)
  /// The Lua reader's wider closed range, which only keeps wild numbers out; validate() then
  /// applies `valid`. Integers are read as integers in it.
  double read_lo = 0.0;
  double read_hi = 0.0;
  unsigned flags = 0;
  const char* doc = "";  ///< one line: why this value
  /// The number (or integer, as a double) in `p`; 0 for the other kinds.
  double value(const P& p) const {
    return kind == FieldKind::number    ? p.*number
           : kind == FieldKind::integer ? static_cast<double>(p.*integer)
                                        : 0.0;
  }
};

/// HapParams' fields in declaration order.
const std::vector<ParamField<HapParams>>& hapFields();
/// FollowerParams' fields in declaration order.
const std::vector<ParamField<FollowerParams>>& followerFields();

/// The row named `name`, or nullptr.
template <class P>
const ParamField<P>* findField(const std::vector<ParamField<P>>& table, const std::string& name) {
  for (const ParamField<P>& f : table)
    if (name == f.name) return &f;
  return nullptr;
}

/// Throws std::invalid_argument("<field> = <value>: expected a value in <range>") for the first
/// number or integer of `p` outside its row's `valid` range (NaN is always outside).
template <class P>
void validateFields(const std::vector<ParamField<P>>& table, const P& p);

/// Parses an enum from its toString() name; false (value untouched) if the name is unknown.
bool parse(const std::string& s, Mode& out);
bool parse(const std::string& s, HazardMode& out);
bool parse(const std::string& s, DecideOn& out);
bool parse(const std::string& s, CostModelKind& out);
bool parse(const std::string& s, SectorRule& out);

/// Text name of an enum value, for logs and JSON.
const char* toString(Mode m);
const char* toString(HazardMode m);
const char* toString(DecideOn m);
const char* toString(CostModelKind m);
const char* toString(SectorRule m);

}  // namespace hapsim::planner
