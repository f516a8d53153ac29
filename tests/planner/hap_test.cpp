// The planner on hand-made GridMaps: parameters, window prune vs Full Tree, re-rooting,
// saturation and hazards, candidates, goal handling, determinism, memory accounting, DrawList.
#include "planner/hap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "planner/draw_planner.h"
#include "planner/params.h"
#include "tests/planner/test_maps.h"

namespace hapsim::planner {
namespace {

HapParams smallWindow(Mode mode = Mode::hap) {
  HapParams p;
  p.mode = mode;
  p.window_size = 8.0;
  return p;
}

// a known flat 40 x 20 m map at 0.1 m, lower-left at the origin
GridMap flat() { return test::flatGrid(400, 200, 0.1, {0.0, 0.0}); }

Plan tickN(Hap& hap, const MapView& map, const Pose2& pose, const Eigen::Vector2d& goal, int n,
           Rng& rng) {
  Plan plan;
  for (int i = 0; i < n; ++i) plan = hap.tick(map, pose, goal, Budget{}, rng);
  return plan;
}

TEST(HapParams, ValidateNamesFieldValueAndRange) {
  HapParams p;
  EXPECT_NO_THROW(p.validate());
  p.step = -1.0;
  try {
    p.validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "step = -1: expected a value in (0, 10]");
  }
  HapParams q;
  q.saturation_sectors = 9;
  EXPECT_THROW(q.validate(), std::invalid_argument);
  HapParams r;
  r.min_node_distance = r.step * 2.0;
  EXPECT_THROW(Hap{r}, std::invalid_argument);
  HapParams nan;
  nan.frontier_known_max = std::nan("");
  EXPECT_THROW(nan.validate(), std::invalid_argument);
  HapParams inf_beta;
  inf_beta.slope_sum_max = std::numeric_limits<double>::infinity();  // β off is allowed
  EXPECT_NO_THROW(inf_beta.validate());
  FollowerParams f;
  f.max_accel = 0.0;
  EXPECT_THROW(f.validate(), std::invalid_argument);
}

TEST(HapParams, FieldTableCoversEveryFieldOnce) {
  HapParams p;
  std::set<std::string> names;
  int doubles = 0;
  for (const ParamField<HapParams>& f : hapFields()) {
    EXPECT_TRUE(names.insert(f.name).second) << f.name;
    EXPECT_NE(*f.doc, '\0') << f.name;
    if (f.kind == FieldKind::number) {
      p.*f.number = p.*f.number + 1.0;  // writable through the table
      ++doubles;
    }
  }
  EXPECT_EQ(names.size(), 61u);
  EXPECT_NEAR(p.step, HapParams{}.step + 1.0, 1e-12);
  EXPECT_GT(doubles, 20);
  EXPECT_EQ(followerFields().size(), 20u);
  Mode m = Mode::hap;
  EXPECT_TRUE(parse("full_tree", m));
  EXPECT_EQ(m, Mode::full_tree);
  EXPECT_FALSE(parse("fulltree", m));
  EXPECT_EQ(m, Mode::full_tree);
  SectorRule r = SectorRule::paper_round;
  EXPECT_TRUE(parse("code_ceil", r));
  EXPECT_EQ(r, SectorRule::code_ceil);
}

// every choice's names parse and print back; a row's range ends name existing rows
template <class P>
void checkRows(const std::vector<ParamField<P>>& table) {
  P p;
  for (const ParamField<P>& f : table) {
    if (f.kind == FieldKind::choice) {
      std::string names = f.choices;
      for (std::size_t at = 0; at < names.size();) {
        const std::size_t end = std::min(names.find(", ", at), names.size());
        const std::string name = names.substr(at, end - at);
        EXPECT_TRUE(f.set_choice(p, name)) << f.name << " " << name;
        EXPECT_EQ(std::string(f.get_choice(p)), name);
        at = end + 2;
      }
      EXPECT_FALSE(f.set_choice(p, "nope")) << f.name;
    }
    if (f.valid.lo_field) {
      EXPECT_NE(findField(table, f.valid.lo_field), nullptr) << f.name;
    }
    if (f.valid.hi_field) {
      EXPECT_NE(findField(table, f.valid.hi_field), nullptr) << f.name;
    }
  }
}

TEST(HapParams, FieldRowsAreConsistent) {
  checkRows(hapFields());
  checkRows(followerFields());
  HapParams p;
  p.graph_edge_radius = p.graph_vertex_spacing - 0.25;  // a range end that is another field
  try {
    p.validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "graph_edge_radius = 1.25: expected a value in [1.5, 20]");
  }
}

TEST(Hap, PruneKeepsEverythingInsideTheWindow) {
  const GridMap map = flat();
  Hap hap(smallWindow());
  Rng rng(1);
  const Eigen::Vector2d goal(38.0, 10.0);
  tickN(hap, map, {{10.0, 10.0}, 0.0}, goal, 30, rng);
  const std::size_t before = hap.tree().size();
  EXPECT_GT(before, 200u);
  // drive 5 m east in 0.25 m steps; after each tick every node lies in the window
  // drive 5 m east in 0.25 m steps. A root change prunes: then every node lies in the window;
  // between root changes the window may run up to root_change_distance ahead of the last prune
  int prunes = 0;
  for (int i = 1; i <= 20; ++i) {
    const Pose2 pose{{10.0 + 0.25 * i, 10.0}, 0.0};
    const Plan plan = hap.tick(map, pose, goal, Budget{}, rng);
    bool rerooted = false;
    for (const PlanEvent& e : plan.events)
      rerooted = rerooted || e.type == PlanEventType::root_changed;
    prunes += rerooted;
    const double slack = rerooted ? 0.0 : 2.0 * hap.params().root_change_distance;
    const Box2 w = windowAround(pose.xy, 8.0 + slack);
    for (NodeId v = 0; v < hap.tree().idBound(); ++v)
      if (hap.tree().alive(v)) {
        ASSERT_TRUE(w.contains(hap.tree().pos(v))) << "tick " << i;
      }
    ASSERT_EQ(hap.checkInvariants(), "") << "tick " << i;
    EXPECT_EQ(plan.stats.tree_nodes, hap.tree().size());
  }
  EXPECT_GT(hap.stats().tree_nodes_pruned, 100u);
  EXPECT_GE(prunes, 6);
  // the root follows the robot
  EXPECT_LT((hap.tree().pos(hap.tree().root()) - Eigen::Vector2d(15.0, 10.0)).norm(), 0.6);
}

TEST(Hap, FullTreeKeepsNodesOutsideTheWindow) {
  const GridMap map = flat();
  Hap hap(smallWindow(Mode::full_tree));
  Rng rng(1);
  const Eigen::Vector2d goal(38.0, 10.0);
  tickN(hap, map, {{10.0, 10.0}, 0.0}, goal, 30, rng);
  for (int i = 1; i <= 20; ++i) hap.tick(map, {{10.0 + 0.25 * i, 10.0}, 0.0}, goal, Budget{}, rng);
  std::size_t outside = 0;
  const Box2 w = windowAround({15.0, 10.0}, 8.0);
  for (NodeId v = 0; v < hap.tree().idBound(); ++v)
    if (hap.tree().alive(v) && !w.contains(hap.tree().pos(v))) ++outside;
  EXPECT_GT(outside, 100u);
  EXPECT_EQ(hap.stats().tree_nodes_pruned, 0u);
  EXPECT_EQ(hap.checkInvariants(), "");
}

TEST(Hap, RerootingKeepsCostsConsistent) {
  const GridMap map = flat();
  Hap hap(smallWindow());
  Rng rng(5);
  const Eigen::Vector2d goal(30.0, 10.0);
  tickN(hap, map, {{10.0, 10.0}, 0.0}, goal, 20, rng);
  int root_changes = 0;
  for (int i = 1; i <= 30; ++i) {
    const Plan plan = hap.tick(map, {{10.0 + 0.2 * i, 10.0 + 0.1 * i}, 0.3}, goal, Budget{}, rng);
    for (const PlanEvent& e : plan.events) root_changes += e.type == PlanEventType::root_changed;
    ASSERT_EQ(hap.checkInvariants(), "");  // includes cost = parent cost + edge, acyclic
    const TreeNode& r = hap.tree().node(hap.tree().root());
    ASSERT_EQ(r.cost, 0.0f);
  }
  EXPECT_GE(root_changes, 8);
}

// a 1 m wall at x in [12, 12.3) across the whole map, robot just west of it
GridMap wallMap() {
  GridMap map = flat();
  for (int iy = 0; iy < map.rows(); ++iy)
    for (int ix = 120; ix < 123; ++ix) map.set(ix, iy, 1.0f);
  return map;
}

TEST(Hap, NodesNextToAWallSaturateIntoPersistentBubbles) {
  const GridMap map = wallMap();
  Hap hap(smallWindow());
  Rng rng(2);
  const Eigen::Vector2d goal(20.0, 10.0);
  int marked = 0;
  for (int i = 0; i < 60; ++i) {
    const Plan plan = hap.tick(map, {{10.0, 10.0}, 0.0}, goal, Budget{}, rng);
    for (const PlanEvent& e : plan.events) marked += e.type == PlanEventType::hazard_marked;
  }
  ASSERT_GT(hap.hazards().size(), 3u);
  EXPECT_EQ(static_cast<std::size_t>(marked), hap.hazards().size());
  for (const Hazard& h : hap.hazards().all()) {
    EXPECT_GT(h.p.x(), 10.5f);  // on the wall side of the robot
    EXPECT_LT(h.p.x(), 12.05f);
    EXPECT_FLOAT_EQ(h.radius, 0.5f);
  }
  EXPECT_EQ(hap.checkInvariants(), "");  // no node inside a bubble, no edge through one
  for (NodeId v = 0; v < hap.tree().idBound(); ++v)
    if (hap.tree().alive(v)) {
      EXPECT_LT(hap.tree().pos(v).x(), 12.0);  // nothing crossed it
    }
  // bubbles outlive the window: drive away west and they are still there
  const std::size_t n = hap.hazards().size();
  for (int i = 1; i <= 40; ++i) hap.tick(map, {{10.0 - 0.25 * i, 10.0}, kPi}, goal, Budget{}, rng);
  EXPECT_GE(hap.hazards().size(), n);
}

TEST(Hap, AFenceWallOutsideTheOperatingAreaMarksNoHazards) {
  // the same wall, now the fence of an operating area that ends at x = 12: edges onto it still
  // fail, but no node saturates on it (the control above marks > 3 bubbles with this seed)
  const GridMap map = wallMap();
  Hap hap(smallWindow());
  hap.setOperatingArea({{{0.5, 0.5}, {12.0, 19.5}}, 1.0f});
  Rng rng(2);
  for (int i = 0; i < 60; ++i) hap.tick(map, {{10.0, 10.0}, 0.0}, {20.0, 10.0}, Budget{}, rng);
  EXPECT_EQ(hap.hazards().size(), 0u);
  EXPECT_GT(hap.tree().size(), 50u);
  EXPECT_EQ(hap.checkInvariants(), "");
  for (NodeId v = 0; v < hap.tree().idBound(); ++v)
    if (hap.tree().alive(v)) {
      EXPECT_LT(hap.tree().pos(v).x(), 12.0);  // the wall still stops the tree
    }
}

TEST(Hap, AnOperatingAreaKeepsTheTreeInsideItOnAMapWithoutWalls) {
  // open flat ground on both sides of x = 12, the operating area's east edge: without the area
  // the tree grows past it, with it no node lies beyond it and no node saturates on its fence
  const GridMap map = flat();
  const OperatingArea area{{{0.5, 0.5}, {12.0, 19.5}}, 3.0f};
  auto eastmost = [](const Hap& hap) {
    double x = -1e9;
    for (NodeId v = 0; v < hap.tree().idBound(); ++v)
      if (hap.tree().alive(v)) x = std::max(x, static_cast<double>(hap.tree().pos(v).x()));
    return x;
  };
  Hap open(smallWindow());
  Rng rng_open(2);
  tickN(open, map, {{10.0, 10.0}, 0.0}, {20.0, 10.0}, 60, rng_open);
  EXPECT_GT(eastmost(open), 12.5);

  Hap fenced(smallWindow());
  fenced.setOperatingArea(area);
  ASSERT_NE(fenced.operatingArea(), nullptr);
  EXPECT_EQ(fenced.operatingArea()->box.hi, area.box.hi);
  Rng rng(2);
  tickN(fenced, map, {{10.0, 10.0}, 0.0}, {20.0, 10.0}, 60, rng);
  EXPECT_GT(fenced.tree().size(), 50u);
  EXPECT_LT(eastmost(fenced), 12.0);
  EXPECT_EQ(fenced.hazards().size(), 0u);
  EXPECT_EQ(fenced.checkInvariants(), "");
}

TEST(Hap, SoftHazardsPenaliseInsteadOfForbidding) {
  const GridMap map = wallMap();
  HapParams p = smallWindow();
  p.hazard_mode = HazardMode::soft;
  p.saturate_leaves_only = true;
  Hap hap(p);
  Rng rng(2);
  for (int i = 0; i < 60; ++i) hap.tick(map, {{10.0, 10.0}, 0.0}, {20.0, 10.0}, Budget{}, rng);
  ASSERT_GT(hap.hazards().size(), 0u);
  int penalised = 0;
  for (NodeId v = 0; v < hap.tree().idBound(); ++v)
    if (hap.tree().alive(v) && hap.tree().node(v).penalty > 1.0f) ++penalised;
  EXPECT_GT(penalised, 0);
  EXPECT_EQ(hap.checkInvariants(), "");
}

TEST(Hap, CandidatesAreLeavesAtTheKnownBoundary) {
  // known only within 3 m of (10, 10)
  GridMap map(400, 200, 0.1, {0.0, 0.0});
  map.fill([](const Eigen::Vector2d& c) {
    return (c - Eigen::Vector2d(10.0, 10.0)).norm() < 3.0 ? 0.0 : GridMap::kUnknown;
  });
  HapParams p = smallWindow();
  p.node_clearance_ahead = 0.0;  // the path ends at the subgoal itself (the trim has its own test)
  Hap hap(p);
  Rng rng(4);
  tickN(hap, map, {{10.0, 10.0}, 0.0}, {30.0, 10.0}, 20, rng);
  // decisions are taken at root changes (Alg. 2): move 0.6 m so the grown tree is judged
  const Plan plan = hap.tick(map, {{10.6, 10.0}, 0.0}, {30.0, 10.0}, Budget{}, rng);
  ASSERT_GT(hap.candidates().size(), 5u);
  for (const Candidate& c : hap.candidates()) {
    ASSERT_TRUE(hap.tree().alive(c.node));
    EXPECT_TRUE(hap.tree().isLeaf(c.node.id));
    const Eigen::Vector2d q = hap.tree().pos(c.node.id);
    EXPECT_LE(knownFraction(map, q, p.frontier_radius, nullptr, p.frontier_readable),
              p.frontier_known_max);
    EXPECT_GT((q - Eigen::Vector2d(10.0, 10.0)).norm(), 1.5);  // near the boundary
    EXPECT_LE(c.nabla_max, p.frontier_known_max);
    ASSERT_NE(c.vertex, kNoVertex);  // V_F joined the graph with its branch
    EXPECT_TRUE(hap.graph().vertex(c.vertex).flags & HistoryGraph::kFrontier);
  }
  EXPECT_EQ(plan.status, PlanStatus::navigating);
  EXPECT_EQ(plan.subgoal.kind, SubgoalKind::local);
  EXPECT_FALSE(plan.global);
  // the local subgoal is the argmin of Cost^T: Dist dominates, so it is on the goal side
  EXPECT_GT(plan.subgoal.xy.x(), 11.5);
  ASSERT_GE(plan.path.size(), 2u);
  EXPECT_NEAR(plan.path.front().x(), 10.6, 1e-9);
  EXPECT_NEAR((plan.path.back().head<2>() - plan.subgoal.xy).norm(), 0.0, 1e-6);
  EXPECT_GT(hap.graph().vertexCount(), 2u);
}

// With fewer than n_δ local candidates the paper goes global whatever the costs. Here every
// local set is "few" (n_δ = 1000): the robot walks 10 m south along the edge of the known
// half-plane (x < 14), and the frontier vertices it left behind are global candidates. The
// leaf ahead of it, nearer the goal than any of them, stays the subgoal with
// few_local_by_global_cost; without it the subgoal is one of the vertices behind.
TEST(Hap, FewLocalCandidatesKeepTheOneCostGRanksFirst) {
  GridMap map(400, 400, 0.1, {0.0, -20.0});
  map.fill([](const Eigen::Vector2d& c) { return c.x() < 14.0 ? 0.0 : GridMap::kUnknown; });
  const Eigen::Vector2d goal(30.0, 0.0);
  auto finalSubgoal = [&](bool by_cost) {
    HapParams p = smallWindow();
    p.min_local_candidates = 1000;
    p.few_local_by_global_cost = by_cost;
    Hap hap(p);
    Rng rng(6);
    Plan plan;
    for (double y = 10.0; y >= 0.0; y -= 0.4)
      plan = tickN(hap, map, {{10.0, y}, 0.0}, goal, 5, rng);
    plan = hap.tick(map, {{10.0, -0.6}, 0.0}, goal, Budget{}, rng);
    return plan.subgoal;
  };
  const Subgoal local = finalSubgoal(true);
  EXPECT_EQ(local.kind, SubgoalKind::local);
  EXPECT_LT(std::fabs(local.xy.y()), 4.0);
  const Subgoal global = finalSubgoal(false);
  EXPECT_EQ(global.kind, SubgoalKind::global);
  EXPECT_GT(global.xy.y(), 4.0);
}

// The local subgoal the robot drives to stops being a candidate once the robot sees round it
// (its 1 m circle known); on that tick the tree's new leaves at the edge of the known ground are
// not grown yet (here: a tick with no growth budget). With keep_explored_subgoal the subgoal stays
// ahead; without it the subgoal becomes a leaf beside a hole that stays unknown, behind and to
// the side (hazard suite, `terrace_along` seed 1: such a trade sent the robot 9 m back from its
// frontier, and the run ended `no_frontier`).
TEST(Hap, ASubgoalSeenRoundIsNotTradedForAWorseCandidate) {
  double horizon = 7.0;  // known ground ends here (x), as a sensor's reach would
  const Eigen::Vector2d hole(5.5, 12.5);
  const test::FunctionMap map(
      400, 200, 0.1, {0.0, 0.0}, [](const Eigen::Vector2d&) { return 0.0; },
      [&](const Eigen::Vector2d& c) { return c.x() < horizon && (c - hole).norm() > 1.0; });
  const Eigen::Vector2d goal(30.0, 10.0);
  auto subgoalAfterTheReveal = [&](bool keep) {
    HapParams p = smallWindow();
    p.keep_explored_subgoal = keep;
    Hap hap(p);
    Rng rng(3);
    horizon = 7.0;
    tickN(hap, map, {{4.0, 10.0}, 0.0}, goal, 30, rng);
    const Subgoal before = hap.tick(map, {{4.0, 10.0}, 0.0}, goal, Budget{}, rng).subgoal;
    EXPECT_EQ(before.kind, SubgoalKind::local);
    EXPECT_GT(before.xy.x(), 6.0);  // a leaf at the edge of the known ground
    // the robot moves on (a root change: the subgoal is chosen again) and sees 2.5 m farther
    horizon = 9.5;
    const Budget none{0, 0, 0};
    return std::make_pair(before, hap.tick(map, {{4.7, 10.0}, 0.0}, goal, none, rng).subgoal);
  };
  const auto [kept_before, kept] = subgoalAfterTheReveal(true);
  EXPECT_EQ(kept.kind, SubgoalKind::local);
  EXPECT_LT((kept.xy - kept_before.xy).norm(), 1e-9);
  const auto [traded_before, traded] = subgoalAfterTheReveal(false);
  EXPECT_EQ(traded.kind, SubgoalKind::local);
  EXPECT_LT((traded.xy - hole).norm(), 2.0);
}

// The robot-centric window forgets the ground it leaves, so a leaf at its edge over ground the
// robot explored earlier borders unknown cells again and reads as a frontier. With
// frontier_seen_memory ∇ counts the cells seen before as known (the dead-end test world: a leaf in
// the explored corridor, its cells forgotten, and one outside it were chosen in turn until the
// progress budget ended the run).
TEST(Hap, GroundSeenBeforeIsNoFrontierOnceTheWindowForgetsIt) {
  // a 4 m wide corridor along x between tall walls; the map knows what lies within 4 m of the
  // robot (the 8 m window), as the engine's robot-centric map does
  Eigen::Vector2d robot(4.0, 10.0);
  const test::FunctionMap map(
      400, 200, 0.1, {0.0, 0.0},
      [](const Eigen::Vector2d& c) { return std::fabs(c.y() - 10.0) < 2.0 ? 0.0 : 3.0; },
      [&](const Eigen::Vector2d& c) { return (c - robot).cwiseAbs().maxCoeff() < 4.0; });
  const Eigen::Vector2d goal(38.0, 10.0);
  // the robot drives 12 m east, back to its start and 5 m east again: the ground round it was
  // all seen before, and the window forgot the east half of it on the way back (the tree too)
  auto candidatesAhead = [&](bool memory) {
    HapParams p = smallWindow();
    p.frontier_seen_memory = memory;
    Hap hap(p);
    Rng rng(4);
    auto drive = [&](double from, double to) {
      const double step = to > from ? 0.4 : -0.4;
      for (int i = 0; i <= static_cast<int>(std::lround((to - from) / step)); ++i) {
        robot = {from + i * step, 10.0};
        tickN(hap, map, {robot, step > 0 ? 0.0 : kPi}, goal, 3, rng);
      }
    };
    drive(4.0, 16.0);
    drive(16.0, 4.0);
    drive(4.0, 9.2);
    int ahead = 0;  // candidates at the window's east edge, 4 m short of where the robot was
    for (const Candidate& c : hap.candidates())
      if (hap.tree().alive(c.node) && hap.tree().pos(c.node.id).x() > robot.x() + 2.0) ++ahead;
    return ahead;
  };
  EXPECT_EQ(candidatesAhead(true), 0);
  EXPECT_GT(candidatesAhead(false), 0);
}

// Every candidate's frontier vertex is reachable on the graph from the root's vertex. A branch
// threads the gaps of unknown rings; merged into a nearby vertex, its straight link crosses a
// ring and fails, and the frontier vertex was left with no edge at all. With
// graph_keeps_branch_links the branch's nodes since the last vertex get their own, linked by
// their tree edges.
TEST(Hap, EveryFrontierVertexStaysReachableOnTheGraph) {
  // known within 4 m of (10, 10), crossed by unknown rings 0.2 m wide (a LiDAR's ring gaps) at
  // 2, 2.8 and 3.6 m, each open in 1.2 m gaps every 40 degrees
  GridMap map(400, 200, 0.1, {0.0, 0.0});
  map.fill([](const Eigen::Vector2d& c) {
    const Eigen::Vector2d d = c - Eigen::Vector2d(10.0, 10.0);
    const double r = d.norm();
    if (r >= 4.0) return GridMap::kUnknown;
    const double arc = std::fmod(std::atan2(d.y(), d.x()) + kPi, 40.0 * kPi / 180.0) * r;
    for (double ring : {2.0, 2.8, 3.6})
      if (std::fabs(r - ring) < 0.1 && arc > 1.2) return GridMap::kUnknown;
    return 0.0f;
  });
  const Eigen::Vector2d goal(30.0, 10.0);
  auto cutOff = [&](bool keep_links, std::uint64_t seed) {
    HapParams p = smallWindow();
    p.graph_keeps_branch_links = keep_links;
    Hap hap(p);
    Rng rng(seed);
    int cut = 0;
    for (int k = 0; k < 4; ++k) {
      tickN(hap, map, {{10.0 + 0.3 * (k % 2), 10.0}, 0.0}, goal, 10, rng);
      const VertexId root = hap.graph().nearestWithin(hap.tree().pos(hap.tree().root()), 1.5);
      std::vector<float> dist;
      std::vector<VertexId> prev;
      hap.graph().shortestFrom(root, dist, prev);
      for (const Candidate& c : hap.candidates())
        if (c.vertex != kNoVertex && !std::isfinite(dist[c.vertex])) ++cut;
    }
    return cut;
  };
  int with = 0, without = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed)
    with += cutOff(true, seed), without += cutOff(false, seed);
  EXPECT_EQ(with, 0);
  EXPECT_GT(without, 0);
}

TEST(Hap, HeadsForTheGoalWhenTheTreeReachesIt) {
  const GridMap map = flat();
  Hap hap(smallWindow());
  Rng rng(9);
  const Eigen::Vector2d goal(12.0, 11.0);  // inside the window
  const Plan plan = tickN(hap, map, {{10.0, 10.0}, 0.0}, goal, 15, rng);
  EXPECT_EQ(plan.status, PlanStatus::navigating);
  EXPECT_EQ(plan.subgoal.kind, SubgoalKind::goal);
  ASSERT_GE(plan.path.size(), 2u);
  EXPECT_NEAR((plan.path.back().head<2>() - goal).norm(), 0.0, 1e-9);
  // on a flat open map the shortcut makes it one straight leg
  EXPECT_EQ(plan.path.size(), 2u);
  const Plan at_goal = hap.tick(map, {goal, 0.0}, goal, Budget{}, rng);
  EXPECT_EQ(at_goal.status, PlanStatus::reached);
  EXPECT_TRUE(at_goal.path.empty());
}

TEST(Hap, GoalInsideABubbleIsUnreachable) {
  const GridMap map = wallMap();
  Hap hap(smallWindow());
  Rng rng(2);
  for (int i = 0; i < 60; ++i) hap.tick(map, {{10.0, 10.0}, 0.0}, {20.0, 10.0}, Budget{}, rng);
  ASSERT_GT(hap.hazards().size(), 0u);
  const Eigen::Vector2d in_bubble = hap.hazards().all().front().p.cast<double>();
  const Plan plan = hap.tick(map, {{10.0, 10.0}, 0.0}, in_bubble, Budget{}, rng);
  EXPECT_EQ(plan.status, PlanStatus::unreachable);
  EXPECT_EQ(plan.unreachable, UnreachableReason::goal_in_hazard);
}

// Frontiers that never lead closer: a robot that never gets nearer the goal nor onto new ground
// ends `unreachable` with reason no_progress once progress_patience ticks have passed, while
// frontiers remain; with the budget off it goes on navigating.
TEST(Hap, NoProgressWithinTheBudgetEndsUnreachable) {
  GridMap map(400, 200, 0.1, {0.0, 0.0});
  map.fill([](const Eigen::Vector2d& c) {
    return (c - Eigen::Vector2d(10.0, 10.0)).norm() < 3.0 ? 0.0 : GridMap::kUnknown;
  });
  auto run = [&](int patience) {
    HapParams p = smallWindow();
    p.progress_patience = patience;
    Hap hap(p);
    Rng rng(5);
    Plan plan;
    int ticks = 0;
    while (ticks < 200 && plan.status != PlanStatus::unreachable) {
      plan = hap.tick(map, {{10.0, 10.0}, 0.0}, {35.0, 10.0}, Budget{}, rng);
      ++ticks;
    }
    return std::make_pair(plan, ticks);
  };
  const auto [stopped, ticks] = run(50);
  EXPECT_EQ(stopped.status, PlanStatus::unreachable);
  EXPECT_EQ(stopped.unreachable, UnreachableReason::no_progress);
  EXPECT_EQ(ticks, 51);  // the first tick stands on new ground
  EXPECT_NEAR(stopped.closest_approach, 25.0, 1e-9);
  EXPECT_TRUE(stopped.path.empty());
  const auto [going, all] = run(0);
  EXPECT_EQ(going.status, PlanStatus::navigating);
  EXPECT_EQ(all, 200);
}

// A goal on ground never seen, walled in by seen ground (a pit's floor in its walls' shadow),
// that the robot has had in view from every side: HAP grows only onto seen ground, so nothing
// can lead there, and the goal is unreachable (goal_unseen) once no 90° arc round it is left
// without a pose in view of it. A side never stood on, poses in the blind zone, unseen ground that
// reaches out past goal_island_radius, or the rule off: no verdict.
TEST(Hap, AGoalUnseenFromEverySideWalledInIsUnreachable) {
  const Eigen::Vector2d goal(15.0, 10.0);
  auto island = [&](bool with_corridor) {
    GridMap map = flat();
    map.fill([&](const Eigen::Vector2d& c) {
      const Eigen::Vector2d d = (c - goal).cwiseAbs();
      const bool pit = d.x() < 1.5 && d.y() < 1.5;
      const bool corridor = with_corridor && c.x() > goal.x() && d.y() < 0.3;  // out to x 40
      return pit || corridor ? GridMap::kUnknown : 0.0;
    });
    return map;
  };
  // one tick at each of the first `sides` of eight bearings 45° apart round the goal, `dist` from
  // it
  auto circle = [&](const GridMap& map, double radius, int sides, double dist) {
    HapParams p = smallWindow();
    p.goal_island_radius = radius;
    Hap hap(p);
    Rng rng(4);
    Plan plan;
    for (int k = 0; k < sides && plan.status != PlanStatus::unreachable; ++k) {
      const double a = -kPi + (k + 0.5) * kPi / 4;
      const Eigen::Vector2d at = goal + dist * Eigen::Vector2d(std::cos(a), std::sin(a));
      plan = hap.tick(map, {at, a + kPi}, goal, Budget{}, rng);
    }
    return plan;
  };
  const GridMap pit = island(false);
  const Plan walled = circle(pit, 5.0, 8, 3.5);
  EXPECT_EQ(walled.status, PlanStatus::unreachable);
  EXPECT_EQ(walled.unreachable, UnreachableReason::goal_unseen);
  EXPECT_EQ(walled.events.back().type, PlanEventType::unreachable);
  EXPECT_NE(circle(pit, 5.0, 6, 3.5).status, PlanStatus::unreachable);  // a 135° arc not stood on
  EXPECT_NE(circle(pit, 5.0, 8, 1.8).status, PlanStatus::unreachable);  // all in the blind zone
  EXPECT_NE(circle(pit, 0.0, 8, 3.5).status, PlanStatus::unreachable);  // off
  EXPECT_NE(circle(island(true), 5.0, 8, 3.5).status, PlanStatus::unreachable);  // reaches out
}

// A robot that does not move although it has a path to drive (a slope it cannot climb from a
// standstill): after stall_patience ticks the ground ahead on its path becomes a hazard bubble,
// just beyond a bubble's radius from the robot, and the path no longer runs through it. Off (0),
// flat ground never gets a bubble.
TEST(Hap, StallMarksTheGroundAheadAsAHazard) {
  const GridMap map = test::flatGrid(400, 200, 0.1, {0.0, 0.0});
  auto run = [&](int patience, std::vector<PlanEvent>& hazards, Plan& last) {
    HapParams p = smallWindow();
    p.stall_patience = patience;
    Hap hap(p);
    Rng rng(3);
    for (int i = 0; i < 40; ++i) {
      last = hap.tick(map, {{10.0, 10.0}, 0.0}, {13.5, 10.0}, Budget{}, rng);
      for (const PlanEvent& e : last.events)
        if (e.type == PlanEventType::hazard_marked) hazards.push_back(e);
    }
  };
  std::vector<PlanEvent> marked, none;
  Plan with, without;
  run(15, marked, with);
  run(0, none, without);
  EXPECT_TRUE(none.empty());
  ASSERT_FALSE(marked.empty());
  EXPECT_LE(marked.size(), 3u);  // one per stall_patience ticks, not one per tick
  const HapParams d = smallWindow();
  const double from_robot = (marked.front().xy - Eigen::Vector2d(10.0, 10.0)).norm();
  EXPECT_GE(from_robot, d.hazard_radius + 0.1 - 1e-9);  // clear of the robot and the root ...
  EXPECT_LE(from_robot, d.hazard_radius + 0.1 + 0.05 + 1e-9);  // ... at the first 5 cm step
  ASSERT_GE(with.path.size(), 2u);
  for (std::size_t i = 1; i < with.path.size(); ++i)  // the newest path stays out of every bubble
    for (const PlanEvent& e : marked)
      EXPECT_GE(pointSegmentDistance(e.xy, with.path[i - 1].head<2>(), with.path[i].head<2>()),
                e.value - 1e-6);
}

// A robot turning on the spot towards its path makes no progress along it for a while, but it is
// moving: the follower at work, not a failed drive. Turning by 0.05 rad a tick (a half turn in
// 6 s at 10 Hz) it marks no hazard; standing still with the same path it does.
TEST(Hap, ATurnOnTheSpotIsNoStall) {
  const GridMap map = test::flatGrid(400, 200, 0.1, {0.0, 0.0});
  auto marks = [&](double yaw_step) {
    HapParams p = smallWindow();
    p.stall_patience = 15;
    Hap hap(p);
    Rng rng(3);
    int n = 0;
    for (int i = 0; i < 60; ++i) {
      const Plan plan = hap.tick(map, {{10.0, 10.0}, i * yaw_step}, {13.5, 10.0}, Budget{}, rng);
      for (const PlanEvent& e : plan.events) n += e.type == PlanEventType::hazard_marked;
    }
    return n;
  };
  EXPECT_EQ(marks(0.05), 0);
  EXPECT_GT(marks(0.0), 0);
}

// known up to a rim at x = 12, unseen beyond (a drop-off's far side)
GridMap rimMap() {
  GridMap map(400, 200, 0.1, {0.0, 0.0});
  map.fill([](const Eigen::Vector2d& c) { return c.x() < 12.0 ? 0.0 : GridMap::kUnknown; });
  return map;
}

// Drives a robot that stands wherever its last path ended, from (9, 10) towards `goal` on `map`,
// for at most 200 ticks or until the planner says reached or unreachable.
Plan driveToPathEnds(const GridMap& map, const HapParams& p, const Eigen::Vector2d& goal,
                     bool* goal_mode = nullptr, int* ticks_out = nullptr, int grow_ticks = 0,
                     std::uint64_t seed = 7) {
  Hap hap(p);
  Rng rng(seed);
  Pose2 pose{{9.0, 10.0}, 0.0};
  Plan plan;
  // the tree may first grow over the window with the robot standing at the start
  for (int i = 0; i < grow_ticks; ++i) plan = hap.tick(map, pose, goal, Budget{}, rng);
  int ticks = 0;
  while (ticks < 200 && plan.status != PlanStatus::unreachable &&
         plan.status != PlanStatus::reached) {
    plan = hap.tick(map, pose, goal, Budget{}, rng);
    if (goal_mode) *goal_mode = *goal_mode || plan.subgoal.kind == SubgoalKind::goal;
    if (!plan.path.empty()) pose.xy = plan.path.back().head<2>();  // drives to the path's end
    ++ticks;
  }
  if (ticks_out) *ticks_out = ticks;
  return plan;
}

// A goal beyond the rim of ground the robot cannot see (known up to x = 12, the goal at 12.2):
// the tree reaches within the tolerance of it, but the path ends where half the body fits
// ahead, outside the tolerance. A robot standing there makes no progress, and once the budget is
// spent the goal is unreachable (before, the goal branch skipped the budget and the run waited
// for its time limit).
TEST(Hap, GoalShortOfReachWithinTheBudgetEndsUnreachable) {
  const GridMap map = rimMap();
  HapParams p = smallWindow();
  p.progress_patience = 50;
  bool goal_mode = false;
  int ticks = 0;
  // grown over the window first, the tree reaches the rim beside the goal before the robot sets
  // off for the map's other edges (frontiers too in this small world)
  const Plan plan = driveToPathEnds(map, p, {12.2, 10.0}, &goal_mode, &ticks, 20);
  EXPECT_TRUE(goal_mode);
  EXPECT_EQ(plan.status, PlanStatus::unreachable);
  EXPECT_EQ(plan.unreachable, UnreachableReason::no_progress);
  EXPECT_LT(ticks, 200);
  EXPECT_GT(plan.closest_approach, p.goal_tolerance);
}

// On the rim map: reached with goal_end_untrimmed; without it the path's end is trimmed back
// outside the tolerance and the run ends unreachable
void expectReachedOnlyWithTheGoalEndKept(const Eigen::Vector2d& goal, std::uint64_t seed) {
  const GridMap map = rimMap();
  HapParams p = smallWindow();
  p.progress_patience = 50;
  EXPECT_EQ(driveToPathEnds(map, p, goal, nullptr, nullptr, 0, seed).status, PlanStatus::reached);
  p.goal_end_untrimmed = false;
  const Plan trimmed = driveToPathEnds(map, p, goal, nullptr, nullptr, 0, seed);
  EXPECT_EQ(trimmed.status, PlanStatus::unreachable);
  EXPECT_GT(trimmed.closest_approach, p.goal_tolerance);
}

// A goal just short of the rim (the goal at 11.9, unseen ground from x = 12): the tree has a node
// within half the tolerance of it, the path to it keeps its end, and the robot reaches the goal
// with its centre half a metre back, over known ground. Trimmed like any path's end
// (goal_end_untrimmed off), the end backs off to 0.55 m before the rim, outside the tolerance,
// and the goal is never reached.
TEST(Hap, AGoalWithinHalfItsToleranceOfTheRimIsReached) {
  expectReachedOnlyWithTheGoalEndKept({11.9, 10.0}, 7);
}

// A goal 3 cm short of the rim (unseen ground from x = 12): the leg to the goal itself fails, as
// its strip touches the unseen cells, and with this seed the tree has no node within half the
// tolerance of the goal, so the rule above does not apply. The leg that stops half the tolerance
// short of the goal passes, and the robot arrives; with goal_end_untrimmed off it never does.
TEST(Hap, AGoalAtTheRimIsReachedByALegHalfTheToleranceShort) {
  expectReachedOnlyWithTheGoalEndKept({11.97, 10.0}, 9);
}

// A frontier leaf at a drop-off's rim (unknown beyond x = 12): the path ends where half the body
// fits ahead of it, node_clearance_ahead before the unknown, never at the rim; off, it may end
// closer.
TEST(Hap, PathEndsWhereTheBodyFitsAheadOfIt) {
  const GridMap map = rimMap();
  auto closest = [&](double ahead) {
    HapParams p = smallWindow();
    p.node_clearance_ahead = ahead;
    Hap hap(p);
    Rng rng(7);
    double worst = 0.0;  // the largest x a path ended at
    for (int i = 0; i < 60; ++i) {
      const Plan plan = hap.tick(map, {{9.0, 10.0}, 0.0}, {20.0, 10.0}, Budget{}, rng);
      if (!plan.path.empty()) worst = std::max(worst, plan.path.back().x());
    }
    return worst;
  };
  const double with = closest(0.5), without = closest(0.0);
  // the strip's bilinear samples need known cells: 0.5 m ahead + half a cell before x = 12
  EXPECT_LE(with, 12.0 - 0.5 - 0.05 + 1e-9);
  EXPECT_GT(without, with + 0.2);
}

TEST(Hap, NothingToExploreEndsUnreachable) {
  // a fully known 6 x 6 m pen (walls all round), goal outside it
  GridMap map = test::flatGrid(200, 200, 0.1, {0.0, 0.0}, 1.0f);
  for (int iy = 70; iy < 130; ++iy)
    for (int ix = 70; ix < 130; ++ix) map.set(ix, iy, 0.0f);
  HapParams p = smallWindow();
  p.no_frontier_patience = 20;
  Hap hap(p);
  Rng rng(3);
  PlanStatus last = PlanStatus::navigating;
  for (int i = 0; i < 80 && last != PlanStatus::unreachable; ++i)
    last = hap.tick(map, {{10.0, 10.0}, 0.0}, {18.0, 18.0}, Budget{}, rng).status;
  EXPECT_EQ(last, PlanStatus::unreachable);
}

// HapParams::fallback_known_max. A corridor closed behind the robot, crossed 2 m ahead by an
// unseen strip 0.4 m wide (a crest's shadow, a ring gap): the tree cannot grow across it (an
// edge over unknown cells fails), and its leaves beside it read ∇ ≈ 0.75 > δ, so no leaf is a
// candidate. Without the last resort the planner says unreachable; with it, after half its
// patience, it sends the robot to a leaf at the strip, from where the strip is seen. ∇ counts
// every known cell here (frontier_readable off): with it the strip's borders are unreadable too,
// the strip reads 0.6 m wide and its leaves are candidates at once (its own test below).
TEST(Hap, ALeafBesideUnseenGroundIsTheLastResortBeforeUnreachable) {
  Eigen::Vector2d robot(6.5, 10.0);
  const test::FunctionMap map(
      400, 200, 0.1, {0.0, 0.0},
      [](const Eigen::Vector2d& c) {
        return std::fabs(c.y() - 10.0) < 2.0 && c.x() > 4.0 ? 0.0 : 3.0;
      },
      [&](const Eigen::Vector2d& c) {
        const bool strip = c.x() > 8.5 && c.x() < 8.9;
        return (c - robot).cwiseAbs().maxCoeff() < 4.0 && (!strip || robot.x() > 7.5);
      });
  const Eigen::Vector2d goal(38.0, 10.0);
  auto run = [&](double fallback, int ticks, Plan& first_subgoal, int& first_tick) {
    robot = {6.5, 10.0};
    HapParams p = smallWindow();
    p.no_frontier_patience = 40;
    p.fallback_known_max = fallback;
    p.frontier_readable = false;
    Hap hap(p);
    Rng rng(5);
    Plan plan;
    first_tick = -1;
    for (int i = 0; i < ticks && plan.status != PlanStatus::unreachable; ++i) {
      plan = hap.tick(map, {robot, 0.0}, goal, Budget{}, rng);
      if (first_tick < 0 && plan.subgoal.kind != SubgoalKind::none) {
        first_subgoal = plan;
        first_tick = i;
      }
    }
    return plan;
  };
  Plan sub;
  int at = 0;
  EXPECT_EQ(run(0.0, 100, sub, at).status, PlanStatus::unreachable);
  EXPECT_LT(at, 0);  // no subgoal ever
  run(0.9, 60, sub, at);
  ASSERT_GE(at, 20);  // not before half the patience
  EXPECT_LT(at, 40);  // before unreachable
  EXPECT_EQ(sub.subgoal.kind, SubgoalKind::local);
  EXPECT_GT(sub.subgoal.xy.x(), 7.8);  // a leaf at the strip, not one behind the robot
  EXPECT_LT(sub.subgoal.xy.x(), 8.5);
}

// For the frontier tests below: a small window, a short no-frontier patience and no last resort,
// so a subgoal is a frontier candidate.
HapParams frontierOnlyParams() {
  HapParams p = smallWindow();
  p.no_frontier_patience = 40;
  p.fallback_known_max = 0.0;
  return p;
}

// The tick (of at most 60, the robot standing still) at which the planner first has a subgoal,
// that tick's plan in `first`; -1 if it has none before it says unreachable or the ticks run out.
int firstSubgoalTick(const HapParams& p, const MapView& map, const Eigen::Vector2d& robot,
                     const Eigen::Vector2d& goal, Plan& first) {
  Hap hap(p);
  Rng rng(5);
  Plan plan;
  for (int i = 0; i < 60 && plan.status != PlanStatus::unreachable; ++i) {
    plan = hap.tick(map, {robot, 0.0}, goal, Budget{}, rng);
    if (plan.subgoal.kind != SubgoalKind::none) {
      first = plan;
      return i;
    }
  }
  return -1;
}

// HapParams::frontier_readable. The same corridor, with the ground 2-4 m ahead of the robot seen
// in every other column only (a LiDAR ring's streaks at range): known cell by cell, yet no edge
// reads a height there (bilinear, NaN beside an unknown cell), so the tree stops at its near
// side. Counting each streak cell as known, the leaves there read ∇ ≈ 0.75 > δ and none is a
// candidate; counting readable ground only, they are the frontier.
TEST(Hap, StreakedGroundTheTreeCannotReadIsAFrontier) {
  const Eigen::Vector2d robot(6.5, 10.0);
  const test::FunctionMap map(
      400, 200, 0.1, {0.0, 0.0},
      [](const Eigen::Vector2d& c) {
        return std::fabs(c.y() - 10.0) < 2.0 && c.x() > 4.0 ? 0.0 : 3.0;
      },
      [&](const Eigen::Vector2d& c) {
        const bool streaked = c.x() > 8.5;
        const bool lit = static_cast<int>(std::floor(c.x() / 0.1)) % 2 == 0;
        return (c - robot).cwiseAbs().maxCoeff() < 4.0 && (!streaked || lit);
      });
  const Eigen::Vector2d goal(38.0, 10.0);
  auto run = [&](bool readable, Plan& first_subgoal) {
    HapParams p = frontierOnlyParams();
    p.frontier_readable = readable;
    return firstSubgoalTick(p, map, robot, goal, first_subgoal);
  };
  Plan sub;
  EXPECT_LT(run(false, sub), 0);  // no subgoal: unreachable
  const int at = run(true, sub);
  ASSERT_GE(at, 0);
  EXPECT_LT(at, 20);  // a frontier, not the last resort
  EXPECT_EQ(sub.subgoal.kind, SubgoalKind::local);
  EXPECT_GT(sub.subgoal.xy.x(), 7.8);  // a leaf at the streaks, not one behind the robot
  EXPECT_LT(sub.subgoal.xy.x(), 8.6);
}

// HapParams::frontier_skip_drops. The same corridor, ending 2 m ahead of the robot at the rim
// of a 3 m pit: its near side lies in the rim's shadow (unknown for 0.4 m), its floor beyond is
// seen in a ring's streaks, unreadable (frontier_readable). The leaves at the rim read as a
// frontier, but nothing reaches the pit from there, and a robot sent to the rim turns beside
// the drop. With the rule they are no candidates.
TEST(Hap, ALeafAtADropOffsRimIsNoFrontier) {
  const Eigen::Vector2d robot(6.5, 10.0);
  const test::FunctionMap map(
      400, 200, 0.1, {0.0, 0.0},
      [](const Eigen::Vector2d& c) {
        if (std::fabs(c.y() - 10.0) >= 2.0 || c.x() <= 4.0) return 3.0;
        return c.x() > 8.5 ? -3.0 : 0.0;
      },
      [&](const Eigen::Vector2d& c) {
        const bool shadow = c.x() > 8.5 && c.x() < 8.9;
        const bool lit = static_cast<int>(std::floor(c.x() / 0.1)) % 2 == 0;
        return (c - robot).cwiseAbs().maxCoeff() < 4.0 && !shadow && (c.x() < 8.9 || lit);
      });
  const Eigen::Vector2d goal(38.0, 10.0);
  auto run = [&](bool skip, Plan& first_subgoal) {
    HapParams p = frontierOnlyParams();
    p.frontier_readable = true;
    p.frontier_skip_drops = skip;
    return firstSubgoalTick(p, map, robot, goal, first_subgoal);
  };
  Plan sub;
  ASSERT_GE(run(false, sub), 0);
  EXPECT_EQ(sub.subgoal.kind, SubgoalKind::local);
  EXPECT_GT(sub.subgoal.xy.x(), 7.8);                          // a leaf at the rim
  EXPECT_LT(run(true, sub), 0) << sub.subgoal.xy.transpose();  // none: no other frontier
}

TEST(Hap, DeterministicForASeed) {
  GridMap map(400, 200, 0.1, {0.0, 0.0});
  map.fill([](const Eigen::Vector2d& c) {
    return (c - Eigen::Vector2d(10.0, 10.0)).norm() < 4.0 ? 0.05 * std::sin(c.x() * 2.0)
                                                          : GridMap::kUnknown;
  });
  auto run = [&](std::uint64_t seed) {
    Hap hap(smallWindow());
    Rng rng(seed);
    Plan plan;
    for (int i = 0; i < 25; ++i)
      plan = hap.tick(map, {{10.0 + 0.05 * i, 10.0}, 0.0}, {30.0, 12.0}, Budget{}, rng);
    return plan;
  };
  const Plan a = run(11), b = run(11), c = run(12);
  EXPECT_EQ(a.stats.tree_nodes_created, b.stats.tree_nodes_created);
  EXPECT_EQ(a.stats.bytes, b.stats.bytes);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]);
  EXPECT_TRUE(a.stats.tree_nodes_created != c.stats.tree_nodes_created || a.path != c.path);
}

TEST(Hap, MemoryAccountingAddsUp) {
  const GridMap map = flat();
  Hap hap(smallWindow());
  Rng rng(1);
  const Plan plan = tickN(hap, map, {{10.0, 10.0}, 0.0}, {30.0, 10.0}, 30, rng);
  const PlanStats& s = plan.stats;
  EXPECT_EQ(s.bytes, s.tree_bytes + s.graph_bytes + s.hazard_bytes + s.other_bytes);
  EXPECT_EQ(hap.bytes(), s.bytes);
  EXPECT_GE(s.tree_bytes, s.tree_nodes * sizeof(TreeNode));
  EXPECT_GE(s.graph_bytes,
            s.graph_vertices * sizeof(GraphVertex) + s.graph_edges * sizeof(GraphEdge));
  EXPECT_EQ(s.tree_nodes_created, hap.tree().created());
  EXPECT_GT(s.iterations, 0);
}

TEST(DrawList, BuildersCoverEveryLayer) {
  const GridMap map = wallMap();
  Hap hap(smallWindow());
  Rng rng(2);
  Plan plan;
  for (int i = 0; i < 40; ++i)
    plan = hap.tick(map, {{10.0, 10.0}, 0.0}, {10.5, 12.5}, Budget{}, rng);
  DrawList dl;
  drawPlanner(hap, plan, dl);
  auto has = [&](const std::string& layer) {
    for (const auto& l : dl.lines)
      if (l.layer == layer && !l.points.empty()) return true;
    for (const auto& l : dl.polylines)
      if (l.layer == layer && !l.points.empty()) return true;
    for (const auto& l : dl.points)
      if (l.layer == layer && !l.points.empty()) return true;
    for (const auto& d : dl.discs)
      if (d.layer == layer) return true;
    return false;
  };
  EXPECT_TRUE(has("tree"));
  EXPECT_TRUE(has("graph"));
  EXPECT_TRUE(has("hazards"));
  EXPECT_TRUE(has("window"));
  EXPECT_TRUE(has("subgoal"));
  EXPECT_TRUE(has("path"));
  std::size_t tree_segments = 0;
  for (const auto& l : dl.lines)
    if (l.layer == "tree") tree_segments += l.points.size() / 2;
  EXPECT_EQ(tree_segments, hap.tree().size() - 1);
  DrawList copy;
  copy.append(dl);
  EXPECT_EQ(copy.discs.size(), dl.discs.size());
  copy.clear();
  EXPECT_TRUE(copy.empty());
}

}  // namespace
}  // namespace hapsim::planner
