// The planner's view of the map: which gaps the fills close and which they must leave unknown
// because a drop the vehicle cannot take could hide there.
#include "engine/map_fill.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/grid_map.h"

namespace hapsim::engine {
namespace {

// 20 x 2 m of 0.1 m cells from (0, 0), all unknown
GridMap strip() { return GridMap(200, 20, 0.1, {0.0, 0.0}); }

// known level ground at z on columns [x0, x1) of every row
void ground(GridMap& m, int x0, int x1, float z = 0.0f) {
  for (int iy = 0; iy < m.rows(); ++iy)
    for (int ix = x0; ix < x1; ++ix) m.set(ix, iy, z);
}

// A gap of 7 cells (0.7 m) along x: at 3 m from a sensor 0.45 m up it is a ring gap that can
// hide no more than a 0.09 m step, and is filled; 1.0 m from the sensor the same gap could hide
// a 0.32 m drop and stays unknown; so does a 2 m gap at 3 m. The old fixed rule (5 cells) fills
// neither 0.7 m gap.
TEST(MapFill, GapRuleFillsWhatCannotHideAStep) {
  GridMap in = strip();
  ground(in, 0, 30);    // x in [0, 3)
  ground(in, 37, 60);   // a 7-cell gap at x in [3.0, 3.7)
  ground(in, 80, 200);  // a 20-cell gap at x in [6.0, 8.0)
  GapRule rule;
  rule.sensor = {0.0, 1.0, 0.45};
  GridMap out(1, 1, 0.1, {0.0, 0.0});
  fillGaps(in, rule, out);
  EXPECT_TRUE(out.known(33, 10));
  EXPECT_FLOAT_EQ(out.height(33, 10), 0.0f);
  EXPECT_FALSE(out.known(70, 10));
  // the sensor 1.0 m before the 7-cell gap: too close to trust it
  rule.sensor = {2.0, 1.0, 0.45};
  fillGaps(in, rule, out);
  EXPECT_FALSE(out.known(33, 10));
  fillGaps(in, 5, out);
  EXPECT_FALSE(out.known(33, 10));
}

// The blind zone (2.5 m around a robot at x = 5): level ground known on the footprint and from the
// first ring out is filled in between; behind the robot, beyond a sensed rim (ground known 1.0 to
// 1.6 m away, then nothing until a pit's floor 2.4 m away) the cells stay unknown. Without the
// footprint rule (own_radius large, as before) the fill bridges the rim to the floor and shows
// the planner a ramp into the pit.
TEST(MapFill, BlindZoneNeverBridgesASensedRim) {
  const Eigen::Vector2d robot(5.0, 1.0);
  GridMap map = strip();
  ground(map, 46, 55);        // the footprint, x in [4.6, 5.5)
  ground(map, 67, 80);        // ahead: the first ring 1.7 m out, and beyond
  ground(map, 34, 40);        // behind: sensed ground up to a rim 1.6 m away (x = 3.4) ...
  ground(map, 0, 26, -2.0f);  // ... and a pit's floor from 2.4 m away (x < 2.6)
  BlindZone zone;
  GridMap a = map;
  fillBlindZone(a, {robot, 0.0, {0.0, 0.0}}, zone);
  EXPECT_TRUE(a.known(60, 10));  // x = 6.05, between the footprint and the first ring
  EXPECT_FLOAT_EQ(a.height(60, 10), 0.0f);
  EXPECT_TRUE(a.known(42, 10));   // x = 4.25, between the footprint and the sensed ground
  EXPECT_FALSE(a.known(30, 10));  // x = 3.05, beyond the rim: never bridged
  zone.own_radius = 100.0;
  GridMap b = map;
  fillBlindZone(b, {robot, 0.0, {0.0, 0.0}}, zone);
  ASSERT_TRUE(b.known(30, 10));  // the old rule bridges the rim to the pit's floor
  EXPECT_LT(b.height(30, 10), -0.5f);
}

// A robot 1.2 m from the fence (x = 6.2) on a 10 % slope up in x: the footprint and the ground
// behind it are known, the void beyond the terrain's end returns nothing, so the cells between
// the robot and the fence have no ring to reach. With the operating area they take the footing's
// plane; without it they stay unknown, and every edge's strip leaving the robot starts on them.
// Cells beyond the fence stay unknown (the planner fences its own view), and ground behind a
// sensed rim stays unknown.
TEST(MapFill, BlindZoneReachesTheFenceWithTheFootingsPlane) {
  const Eigen::Vector2d robot(5.0, 1.0);
  const Footing foot{robot, 0.5, {0.1, 0.0}};
  GridMap map = strip();
  ground(map, 46, 55, 0.5f);  // the footprint
  ground(map, 0, 33, 0.2f);   // behind: the first ring and beyond
  const Eigen::AlignedBox2d area(Eigen::Vector2d(-10.0, -10.0), Eigen::Vector2d(6.2, 10.0));
  BlindZone zone;
  GridMap a = map;
  fillBlindZone(a, foot, zone, &area);
  ASSERT_TRUE(a.known(58, 10));  // x = 5.85, between the robot and the fence
  EXPECT_NEAR(a.height(58, 10), 0.5 + 0.1 * 0.85, 1e-5);
  EXPECT_FALSE(a.known(63, 10));  // x = 6.35, beyond the fence
  GridMap b = map;
  fillBlindZone(b, foot, zone);
  EXPECT_FALSE(b.known(58, 10));
  // a sensed strip between the footprint and the cell is a rim: the fence does not bridge it
  ground(map, 58, 59, 0.5f);  // x = 5.85, beyond the footprint's 0.7 m
  GridMap c = map;
  fillBlindZone(c, foot, zone, &area);
  EXPECT_FALSE(c.known(60, 10));  // x = 6.05
  EXPECT_TRUE(c.known(56, 10));   // x = 5.65, between the footprint and the strip
}

// A robot that drove up to a pit's rim along x and stands with its footprint at the rim: the
// footprint is the inward known cell, and the pit's floor (seen from afar, 2 m below) lies 1.5 m
// ahead of the rim. The robot's earlier poses, 3-4 m back, had the cells over the rim in view; they
// are unknown because the rim hid them, so with the history they stay unknown. Without it the
// fill bridges the rim to the floor as a 50 % ramp. At the start (one pose) the same cells are
// the mount's blind zone and are filled.
TEST(MapFill, BlindZoneNeverFillsWhatAnEarlierPoseHadInView) {
  const Eigen::Vector2d robot(5.0, 1.0);
  GridMap map = strip();
  ground(map, 0, 55);           // the ground the robot came over, up to the rim at x = 5.5
  ground(map, 70, 200, -2.0f);  // the pit's floor from x = 7.0
  const Footing foot{robot, 0.0, {0.0, 0.0}};
  BlindZone zone;
  zone.own_radius = 0.6;
  BlindHistory drove(zone.radius);
  for (double x = 1.0; x <= 5.0 + 1e-9; x += 0.1) drove.add({x, 1.0});
  GridMap a = map;
  fillBlindZone(a, foot, zone, nullptr, &drove);
  EXPECT_FALSE(a.known(60, 10));  // x = 6.05, over the rim
  GridMap b = map;
  fillBlindZone(b, foot, zone);
  ASSERT_TRUE(b.known(60, 10));
  EXPECT_LT(b.height(60, 10), -0.5f);  // a ramp into the pit
  BlindHistory start(zone.radius);
  start.add(robot);
  GridMap c = map;
  fillBlindZone(c, foot, zone, nullptr, &start);
  EXPECT_TRUE(c.known(60, 10));
  EXPECT_FALSE(drove.hidden({6.05, 1.0}));
  EXPECT_TRUE(start.hidden({6.05, 1.0}));
}

// hidden() holds for a cell within the radius of every pose added so far.
TEST(MapFill, BlindHistoryKeepsTheCellsNoPoseHadOutOfReach) {
  BlindHistory h(2.5);
  EXPECT_TRUE(h.hidden({9.0, 9.0}));  // no pose yet: nothing was in view
  h.add({0.0, 0.0});
  h.add({2.0, 0.0});
  EXPECT_TRUE(h.hidden({1.0, 2.0}));    // 2.24 m from both
  EXPECT_FALSE(h.hidden({-1.0, 0.0}));  // 3 m from the second
  h.add({4.0, 0.0});
  EXPECT_TRUE(h.hidden({2.0, 0.5}));
  EXPECT_FALSE(h.hidden({1.0, 2.0}));  // 3.6 m from the third
  h.add({5.1, 0.0});                   // more than a diameter from the first: no cell is left
  EXPECT_FALSE(h.hidden({2.55, 0.0}));
  EXPECT_FALSE(h.hidden({5.1, 0.0}));
}

}  // namespace
}  // namespace hapsim::engine
