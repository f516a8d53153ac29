// The Planner interface, the registry, the oracle, the mapless baseline and the docs' example.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "planner/example_planner.h"
#include "planner/feasibility.h"
#include "planner/greedy_planner.h"
#include "planner/hap_planner.h"
#include "planner/oracle.h"
#include "planner/registry.h"
#include "tests/planner/test_maps.h"

namespace hapsim::planner {
namespace {

using test::flatGrid;

// 30 x 20 m flat ground, fully known, 0.1 m cells, lower-left corner at the origin
GridMap flat() { return flatGrid(300, 200, 0.1, {0.0, 0.0}); }

// `flat` with a 1 m high wall across x = 15 m from y = 0 to y = wall_top (m)
GridMap walled(double wall_top) {
  GridMap m = flat();
  for (int iy = 0; iy < m.rows(); ++iy)
    for (int ix = 148; ix < 152; ++ix)
      if (m.cellCenter(ix, iy).y() < wall_top) m.set(ix, iy, 1.0f);
  return m;
}

HapParams params() {
  HapParams p;
  p.footprint_half_width = 0.3;
  return p;
}

TEST(Registry, KnowsEveryBuiltInAndNamesThemForAnUnknownOne) {
  for (const char* n : {"hap", "full_tree", "hap_local", "hap_no_bubbles", "hap_endpoint_slope",
                        "greedy_local", "oracle", "example_straight"}) {
    ASSERT_NE(findPlanner(n), nullptr) << n;
    const std::unique_ptr<Planner> p = makePlanner(n, HapParams{});
    EXPECT_EQ(p->name(), n);
    EXPECT_EQ(p->usesGroundTruth(), std::string(n) == "oracle") << n;
  }
  try {
    makePlanner("happ", HapParams{});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'happ'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("hap, full_tree, hap_local"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(registerPlanner({"hap", "", nullptr,
                                [](const HapParams& p) -> std::unique_ptr<Planner> {
                                  return std::make_unique<StraightLinePlanner>(p);
                                },
                                false}),
               std::invalid_argument);
  EXPECT_THROW(registerPlanner({"Bad Name", "", nullptr, nullptr, false}), std::invalid_argument);
}

TEST(Registry, AblationsChangeOnlyTheirSwitches) {
  const HapParams base;
  const HapParams ft = effectiveParams("full_tree", base);
  EXPECT_EQ(ft.mode, Mode::full_tree);
  const HapParams nb = effectiveParams("hap_no_bubbles", base);
  EXPECT_EQ(nb.hazard_mode, HazardMode::soft);
  EXPECT_EQ(nb.soft_max_penalty, 1.0);
  const HapParams es = effectiveParams("hap_endpoint_slope", base);
  EXPECT_EQ(es.meta_segments, 1);
  EXPECT_TRUE(std::isinf(es.slope_sum_max));
  EXPECT_EQ(es.footprint_half_width, base.footprint_half_width);
  const HapParams h = effectiveParams("hap", base);
  EXPECT_EQ(h.meta_segments, base.meta_segments);
  EXPECT_EQ(h.hazard_mode, base.hazard_mode);
}

// the wrapper adds nothing: the same plans as Hap itself, bit for bit
TEST(HapPlanner, GivesHapsPlansBitForBit) {
  const GridMap map = flat();
  Hap hap(HapParams{});
  const std::unique_ptr<Planner> wrapped = makePlanner("hap", HapParams{});
  Rng r1(7), r2(7);
  for (int i = 0; i < 30; ++i) {
    const Pose2 pose{{5.0 + 0.1 * i, 10.0}, 0.0};
    const Plan a = hap.tick(map, pose, {25.0, 12.0}, Budget{}, r1);
    const Plan b = wrapped->tick(map, pose, {25.0, 12.0}, Budget{}, r2);
    ASSERT_EQ(a.path, b.path) << "tick " << i;
    ASSERT_EQ(a.stats.tree_nodes_created, b.stats.tree_nodes_created);
  }
  EXPECT_EQ(wrapped->checkInvariants(), "");
  DrawList dl;
  wrapped->draw(Plan{}, dl, &map);
  EXPECT_FALSE(dl.empty());  // the tree at least
}

TEST(Oracle, OnFlatGroundIsTheStraightLine) {
  const GridMap map = flat();
  const Eigen::Vector2d s(2.05, 3.05), g(27.05, 15.05);
  const OraclePath p = shortestFeasiblePath(map, s, g, 0.01, params());
  ASSERT_TRUE(p.found);
  const double straight = (g - s).norm();
  // the shortcut straightens the lattice path (its legs join lattice points near the line)
  EXPECT_GE(p.length_m, straight - 0.011);
  EXPECT_LT(p.length_m, 1.002 * straight);
  EXPECT_GT(p.lattice_length_m, straight - 1e-9);
  // 16-connected: within 2 % of straight for any direction (8-connected would give up to 8 %)
  EXPECT_LT(p.lattice_length_m, 1.02 * straight);
  EXPECT_EQ(p.waypoints.front(), s);
  EXPECT_LT((p.waypoints.back() - g).norm(), 0.08);
}

TEST(Oracle, GoesThroughTheGapAndEveryLegIsFeasible) {
  const GridMap map = walled(16.0);  // a gap from y = 16 to 20 m
  const HapParams p = params();
  const Eigen::Vector2d s(5.0, 5.0), g(25.0, 5.0);
  const OraclePath path = shortestFeasiblePath(map, s, g, 0.5, p);
  ASSERT_TRUE(path.found);
  EXPECT_GT(path.length_m, 2.0 * std::hypot(10.0, 11.0) - 0.5);  // around the wall's end
  EXPECT_LT(path.length_m, path.lattice_length_m + 1e-9);
  bool above = false;
  for (std::size_t i = 1; i < path.waypoints.size(); ++i) {
    const Eigen::Vector2d a = path.waypoints[i - 1], b = path.waypoints[i];
    if (i > 1) {
      EXPECT_TRUE(checkEdge(map, a, b, p, 1).ok()) << i;
    }
    above = above || b.y() > 16.0;
  }
  EXPECT_TRUE(above);
  EXPECT_LE((path.waypoints.back() - g).norm(), 0.5 + 1e-9);
}

TEST(Oracle, NoPathThroughAClosedWallOrFromUnknownGround) {
  const GridMap map = walled(100.0);
  EXPECT_FALSE(shortestFeasiblePath(map, {5.0, 5.0}, {25.0, 5.0}, 0.5, params()).found);
  GridMap unknown(50, 50, 0.1, {0.0, 0.0});
  EXPECT_FALSE(shortestFeasiblePath(unknown, {1.0, 1.0}, {4.0, 4.0}, 0.5, params()).found);
}

TEST(Oracle, TheSteeperAlphaDecides) {
  // a 15° ramp across the way (rise along x between x = 10 and 20 m)
  GridMap map = flat();
  map.fill([](const Eigen::Vector2d& c) {
    return std::tan(degToRad(15.0)) * std::clamp(c.x() - 10.0, 0.0, 10.0);
  });
  HapParams p = params();
  p.slope_sum_max = std::numeric_limits<double>::infinity();
  p.slope_max = slopeFromDeg(20.0);
  const OraclePath up = shortestFeasiblePath(map, {5.0, 10.0}, {25.0, 10.0}, 0.5, p);
  ASSERT_TRUE(up.found);
  EXPECT_LT(up.length_m, 19.6);
  // at 13° the ramp is climbed at a slant (slope 15° x cos of the angle to the fall line, the
  // strip's cross slope 15° x its sine): a detour
  p.slope_max = slopeFromDeg(13.0);
  const OraclePath slant = shortestFeasiblePath(map, {5.0, 10.0}, {25.0, 10.0}, 0.5, p);
  ASSERT_TRUE(slant.found);
  EXPECT_GT(slant.length_m, 1.05 * up.length_m);
  // at 7° no heading keeps both below α
  p.slope_max = slopeFromDeg(7.0);
  EXPECT_FALSE(shortestFeasiblePath(map, {5.0, 10.0}, {25.0, 10.0}, 0.5, p).found);
}

TEST(OraclePlanner, PlansOnTheTruthNotOnTheMapItIsShown) {
  auto truth = std::make_shared<GridMap>(walled(16.0));
  OraclePlanner oracle(params());
  Rng rng(1);
  GridMap unknown(10, 10, 0.1, {0.0, 0.0});  // the robot's map: it knows nothing
  EXPECT_THROW(oracle.tick(unknown, {{5.0, 5.0}, 0.0}, {25.0, 5.0}, Budget{}, rng),
               std::logic_error);
  oracle.setGroundTruth(truth);
  Plan plan = oracle.tick(unknown, {{5.0, 5.0}, 0.0}, {25.0, 5.0}, Budget{}, rng);
  ASSERT_EQ(plan.status, PlanStatus::navigating);
  ASSERT_GE(plan.path.size(), 3u);
  EXPECT_EQ(plan.path.front().head<2>(), Eigen::Vector2d(5.0, 5.0));
  // further along, the passed waypoints are dropped; off the path it plans again from the robot
  const Eigen::Vector2d mid = plan.path[1].head<2>();
  plan = oracle.tick(unknown, {mid, 0.0}, {25.0, 5.0}, Budget{}, rng);
  EXPECT_EQ(plan.path.front().head<2>(), mid);
  EXPECT_NE(plan.path[1].head<2>(), mid);
  plan = oracle.tick(unknown, {{24.8, 5.0}, 0.0}, {25.0, 5.0}, Budget{}, rng);
  EXPECT_EQ(plan.status, PlanStatus::reached);
  // a goal behind a closed wall is unreachable at once
  OraclePlanner closed(params());
  closed.setGroundTruth(std::make_shared<GridMap>(walled(100.0)));
  plan = closed.tick(unknown, {{5.0, 5.0}, 0.0}, {25.0, 5.0}, Budget{}, rng);
  EXPECT_EQ(plan.status, PlanStatus::unreachable);
}

TEST(GreedyLocal, HeadsForTheGoalAndTurnsAsideAtAWall) {
  GreedyLocalPlanner greedy(params());
  Rng rng(1);
  const GridMap open = flat();
  Plan plan = greedy.tick(open, {{5.0, 10.0}, 0.0}, {25.0, 10.0}, Budget{}, rng);
  ASSERT_EQ(plan.status, PlanStatus::navigating);
  ASSERT_EQ(plan.path.size(), 2u);
  EXPECT_NEAR(plan.path[1].x(), 5.0 + GreedyLocalPlanner::kLookahead, 1e-9);
  EXPECT_NEAR(plan.path[1].y(), 10.0, 1e-9);
  // right in front of a wall: a leg that does not cross it
  const GridMap wall = walled(100.0);
  plan = greedy.tick(wall, {{14.0, 10.0}, 0.0}, {25.0, 10.0}, Budget{}, rng);
  ASSERT_EQ(plan.status, PlanStatus::navigating);
  EXPECT_LT(plan.path[1].x(), 14.75);
  EXPECT_TRUE(checkEdge(wall, plan.path[0].head<2>(), plan.path[1].head<2>(), params(), 10).ok());
}

TEST(GreedyLocal, WithoutMemoryItGivesUpBeforeAClosedWall) {
  HapParams p = params();
  p.progress_patience = 50;
  GreedyLocalPlanner greedy(p);
  Rng rng(1);
  const GridMap wall = walled(100.0);
  Plan plan;
  int ticks = 0;
  for (; ticks < 200 && plan.status != PlanStatus::unreachable; ++ticks)
    plan = greedy.tick(wall, {{14.0, 10.0}, 0.0}, {25.0, 10.0}, Budget{}, rng);
  EXPECT_EQ(plan.status, PlanStatus::unreachable);
  EXPECT_EQ(plan.unreachable, UnreachableReason::no_progress);
  EXPECT_EQ(ticks, 50);
}

TEST(ExamplePlanner, DrivesStraightAndGivesUpWhenBlocked) {
  HapParams p = params();
  p.no_frontier_patience = 5;
  StraightLinePlanner example(p);
  Rng rng(1);
  const GridMap open = flat();
  Plan plan = example.tick(open, {{5.0, 10.0}, 0.0}, {7.0, 10.0}, Budget{}, rng);
  ASSERT_EQ(plan.status, PlanStatus::navigating);
  EXPECT_EQ(plan.path.back().head<2>(), Eigen::Vector2d(7.0, 10.0));
  const GridMap wall = walled(100.0);
  for (int i = 0; i < 4; ++i) {
    plan = example.tick(wall, {{14.0, 10.0}, 0.0}, {25.0, 10.0}, Budget{}, rng);
    EXPECT_EQ(plan.status, PlanStatus::no_frontier) << i;
    EXPECT_EQ(plan.path.size(), 1u);  // stand still
  }
  plan = example.tick(wall, {{14.0, 10.0}, 0.0}, {25.0, 10.0}, Budget{}, rng);
  EXPECT_EQ(plan.status, PlanStatus::unreachable);
  plan = example.tick(open, {{6.8, 10.0}, 0.0}, {7.0, 10.0}, Budget{}, rng);
  EXPECT_EQ(plan.status, PlanStatus::reached);
}

TEST(Planner, EveryPlannerKeepsInsideTheOperatingAreaOnAMapWithoutWalls) {
  // open flat ground; the operating area ends at x = 6.5, 1.5 m ahead of the robot
  const GridMap open = flat();
  const OperatingArea area{{{0.5, 0.5}, {6.5, 19.5}}, 3.0f};
  Rng rng(1);
  StraightLinePlanner example(params());
  example.setOperatingArea(area);
  Plan plan = example.tick(open, {{5.0, 10.0}, 0.0}, {7.0, 10.0}, Budget{}, rng);
  EXPECT_EQ(plan.status, PlanStatus::no_frontier);  // the leg to the goal meets the fence
  EXPECT_EQ(plan.path.size(), 1u);

  GreedyLocalPlanner greedy(params());
  greedy.setOperatingArea(area);
  plan = greedy.tick(open, {{5.0, 10.0}, 0.0}, {25.0, 10.0}, Budget{}, rng);
  ASSERT_EQ(plan.status, PlanStatus::navigating);
  EXPECT_LT(plan.path[1].x(), 6.5 - params().footprint_half_width);
  const FencedMap view(open, &area);
  EXPECT_TRUE(checkEdge(view, plan.path[0].head<2>(), plan.path[1].head<2>(), params(), 10).ok());

  const std::unique_ptr<Planner> hap = makePlanner("hap", params());
  hap->setOperatingArea(area);
  for (int i = 0; i < 40; ++i)
    plan = hap->tick(open, {{5.0, 10.0}, 0.0}, {25.0, 10.0}, Budget{}, rng);
  const Hap& h = dynamic_cast<const HapPlanner&>(*hap).hap();
  ASSERT_GT(h.tree().size(), 10u);
  for (NodeId v = 0; v < h.tree().idBound(); ++v)
    if (h.tree().alive(v)) {
      EXPECT_LT(h.tree().pos(v).x(), 6.5);
    }
}

}  // namespace
}  // namespace hapsim::planner
