// Closed-loop scenarios on hand-made worlds (no engine): a kinematic robot follows the plans and
// the map reveals cells within the sensor radius. Each scenario must succeed for 20 fixed seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "planner/hap_planner.h"
#include "planner/oracle.h"
#include "tests/planner/worlds.h"

namespace hapsim::planner {
namespace {

using planner::Budget;
using planner::Hap;
using planner::Plan;
using planner::Pose2;
using testing::LoopConfig;
using testing::LoopResult;
using testing::World;

constexpr int kSeeds = 20;

LoopConfig config() {
  LoopConfig c;
  c.invariant_every = 5;
  return c;
}

struct Summary {
  int reached = 0, blocked = 0, broken = 0, with_global = 0, with_graph_path = 0;
  double distance = 0.0;
};

Summary runSeeds(const World& w, const HapParams& p, int seeds = kSeeds) {
  Summary s;
  for (int seed = 0; seed < seeds; ++seed) {
    const LoopResult r = testing::runClosedLoop(w, p, FollowerParams{}, 1000 + seed, config());
    s.reached += r.reached;
    s.blocked += r.entered_blocked;
    s.broken += !r.invariant_error.empty();
    s.with_global += r.global_subgoals > 0;
    s.with_graph_path += r.global_ticks > 0;
    s.distance += r.distance;
    EXPECT_TRUE(r.reached) << w.name << " seed " << seed << " status " << static_cast<int>(r.status)
                           << " " << toString(r.unreachable) << " after " << r.ticks << " ticks, "
                           << r.distance << " m";
    EXPECT_FALSE(r.entered_blocked) << w.name << " seed " << seed;
    EXPECT_EQ(r.invariant_error, "") << w.name << " seed " << seed;
  }
  return s;
}

double straightLine(const World& w) { return (w.goal - w.start).norm(); }

TEST(Scenario, Flat) {
  const World w = testing::flatWorld();
  const Summary s = runSeeds(w, HapParams{});
  EXPECT_EQ(s.reached, kSeeds);
  EXPECT_LT(s.distance / kSeeds, 1.15 * straightLine(w));  // nearly straight on open ground
}

TEST(Scenario, Ramp) {
  const World w = testing::rampWorld();
  const Summary s = runSeeds(w, HapParams{});
  EXPECT_EQ(s.reached, kSeeds);
}

TEST(Scenario, RampTooSteepForTheSlopeLimitIsNotClimbed) {
  // α = 8°: the 12° ramp is too steep straight up, and diagonally too (along-track and cross
  // slope are both 12° x 0.707 = 8.5° at best): the plateau goal is never reached
  World w = testing::rampWorld();
  HapParams p;
  p.slope_max = slopeFromDeg(8.0);
  p.no_frontier_patience = 30;
  for (int seed = 0; seed < 3; ++seed) {
    LoopConfig c = config();
    c.max_ticks = 1500;
    const LoopResult r = testing::runClosedLoop(w, p, FollowerParams{}, 1000 + seed, c);
    EXPECT_FALSE(r.reached);
    for (const Eigen::Vector2d& q : r.trajectory) ASSERT_LT(q.x(), 8.5) << "climbed the ramp";
  }
}

TEST(Scenario, Wall) {
  const World w = testing::wallWorld();
  const Summary s = runSeeds(w, HapParams{});
  EXPECT_EQ(s.reached, kSeeds);
  EXPECT_EQ(s.blocked, 0);
}

TEST(Scenario, UnknownHole) {
  const World w = testing::holeWorld();
  const Summary s = runSeeds(w, HapParams{});
  EXPECT_EQ(s.reached, kSeeds);
  EXPECT_EQ(s.blocked, 0);  // never drove into the never-seen region
}

TEST(Scenario, DeadEndCorridorNeedsAGlobalSubgoalAndAGraphPath) {
  const World w = testing::deadEndWorld();
  // the world and its start 2.5 m inside the corridor were laid out for a 0.3 m strip (the
  // default until the Scout's 0.5 m); with 0.5 m one seed of 20 does not reach the
  // goal (docs/planner.md, known limits)
  HapParams p;
  p.footprint_half_width = 0.3;
  // Without frontier_seen_memory a few seeds of this world end outside the corridor, flipping
  // between a leaf inside it (its cells forgotten as the window moved on) and one beyond it until
  // the progress budget ends the run: 96 of 100 reach the goal. With it the explored corridor is
  // no frontier again: 99 of 100, most by a global subgoal and a graph path (a few leave the
  // corridor by the tree alone: the open end is 2.5 m behind the start).
  constexpr int kMany = 100;
  int reached = 0, on_the_graph = 0;
  for (int seed = 0; seed < kMany; ++seed) {
    const LoopResult r = testing::runClosedLoop(w, p, FollowerParams{}, 1000 + seed, config());
    EXPECT_FALSE(r.entered_blocked) << "seed " << seed;
    EXPECT_EQ(r.invariant_error, "") << "seed " << seed;
    reached += r.reached;
    on_the_graph += r.reached && r.global_subgoals > 0 && r.global_ticks > 0;
  }
  EXPECT_GE(reached, 97);
  EXPECT_GE(on_the_graph, reached * 9 / 10);
}

// the hap_local ablation (planner/registry.h): without the graph there is no way back out of the
// corridor, which HAP takes in every seed above
TEST(Scenario, WithoutTheHistoryGraphTheDeadEndIsNotLeftByAGraphPath) {
  const World w = testing::deadEndWorld();
  HapParams p;
  p.footprint_half_width = 0.3;
  int reached = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    HapPlanner local("hap_local", p, false);
    const LoopResult r =
        testing::runPlannerLoop(w, local, p.window_size, FollowerParams{}, 1000 + seed, config());
    EXPECT_EQ(r.global_subgoals, 0) << "seed " << seed;
    EXPECT_EQ(r.global_ticks, 0) << "seed " << seed;
    EXPECT_EQ(r.invariant_error, "") << "seed " << seed;
    reached += r.reached;
  }
  EXPECT_LT(reached, kSeeds / 2);
}

// the oracle sees the true world: it drives every hand-made world straight to its goal
TEST(Scenario, TheOracleDrivesEveryWorldToTheGoal) {
  for (const World& w : {testing::flatWorld(), testing::rampWorld(), testing::wallWorld(),
                         testing::holeWorld(), testing::deadEndWorld()}) {
    HapParams p;
    p.footprint_half_width = 0.3;
    OraclePlanner oracle(p);
    oracle.setGroundTruth(std::make_shared<GridMap>(w.truth));
    const OraclePath best = shortestFeasiblePath(w.truth, w.start, w.goal, p.goal_tolerance, p);
    ASSERT_TRUE(best.found) << w.name;
    const LoopResult r =
        testing::runPlannerLoop(w, oracle, p.window_size, FollowerParams{}, 1, config());
    EXPECT_TRUE(r.reached) << w.name;
    EXPECT_FALSE(r.entered_blocked) << w.name;
    EXPECT_LT(r.distance, 1.1 * best.length_m + 0.5) << w.name;
  }
}

TEST(Scenario, FullTreeBaselineAlsoGetsThere) {
  HapParams p;
  p.mode = Mode::full_tree;
  const Summary flat = runSeeds(testing::flatWorld(), p, 5);
  EXPECT_EQ(flat.reached, 5);
  const Summary wall = runSeeds(testing::wallWorld(), p, 5);
  EXPECT_EQ(wall.reached, 5);
}

// the scripted 35 m drive of `hapsim bench planner`, the same for both modes (no timing: memory
// is deterministic)
planner::PlanStats scriptedDrive(Mode mode, double at_m, planner::PlanStats* midway) {
  using bench::WeaveDrive;
  const World w = bench::hillsWorld(35.0);
  HapParams p;
  p.mode = mode;
  Hap hap(p);
  Rng rng(1);
  testing::RevealingMap map(w, p.window_size, WeaveDrive::kSensorRadius);
  Plan plan;
  for (int t = -WeaveDrive::kWarmupTicks; t <= WeaveDrive::ticks(35.0); ++t) {
    const Pose2 pose = WeaveDrive::poseAt(w, WeaveDrive::distanceAt(t));
    map.update(pose.xy);
    plan = hap.tick(map, pose, w.goal, Budget{}, rng);
    if (t == WeaveDrive::ticks(at_m) && midway) *midway = plan.stats;
  }
  return plan.stats;
}

TEST(Scenario, HapTreeMemoryStaysFlatWhileTheFullTreeGrows) {
  planner::PlanStats hap_mid, full_mid;
  const planner::PlanStats hap = scriptedDrive(Mode::hap, 10.0, &hap_mid);
  const planner::PlanStats full = scriptedDrive(Mode::full_tree, 10.0, &full_mid);
  // HAP's tree stays the window's size; the Full Tree keeps everything it ever grew
  EXPECT_LT(static_cast<double>(hap.tree_nodes), 1.2 * static_cast<double>(hap_mid.tree_nodes));
  EXPECT_LT(static_cast<double>(hap.tree_bytes), 1.2 * static_cast<double>(hap_mid.tree_bytes));
  EXPECT_GT(static_cast<double>(full.tree_nodes), 2.0 * static_cast<double>(full_mid.tree_nodes));
  EXPECT_LT(static_cast<double>(hap.tree_bytes), 0.3 * static_cast<double>(full.tree_bytes));
  EXPECT_LT(hap.bytes, full.bytes);
  // the graph and the hazards are kept by both
  EXPECT_GT(hap.graph_vertices, hap_mid.graph_vertices);
  EXPECT_GT(hap.tree_nodes_pruned, 1000u);
  EXPECT_EQ(full.tree_nodes_pruned, 0u);
}

TEST(Scenario, AuthorsCodeSwitchesStillDriveOnOpenGround) {
  // endpoint-only check, β off, soft hazards on leaves only, decide on arrival, n_δ = 1, code
  // costs and sector rule, no footprint: the reference-code ablation
  HapParams p;
  p.meta_segments = 1;
  p.slope_sum_max = std::numeric_limits<double>::infinity();
  p.footprint_half_width = 0.0;
  p.hazard_mode = HazardMode::soft;
  p.saturate_leaves_only = true;
  p.decide_on = DecideOn::arrival;
  p.min_local_candidates = 1;
  p.cost_model = CostModelKind::code;
  p.sector_rule = SectorRule::code_ceil;
  const Summary s = runSeeds(testing::flatWorld(), p, 5);
  EXPECT_EQ(s.reached, 5);
}

}  // namespace
}  // namespace hapsim::planner
