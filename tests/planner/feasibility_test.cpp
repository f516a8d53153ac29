// Edge feasibility (Eq. 3-4) and the known-area fraction ∇ (Eq. 6).
#include "planner/feasibility.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/planner/test_maps.h"

namespace hapsim::planner {
namespace {

using test::FunctionMap;

HapParams lineParams() {
  HapParams p;
  p.footprint_half_width = 0.0;  // the paper's line check
  return p;
}

FunctionMap ramp(double deg_slope) {
  const double s = std::tan(degToRad(deg_slope));
  return FunctionMap(100, 100, 0.1, {0.0, 0.0},
                     [s](const Eigen::Vector2d& p) { return s * p.x(); });
}

TEST(Feasibility, RampAgainstSlopeMax) {
  const FunctionMap map = ramp(15.0);
  HapParams p = lineParams();
  p.slope_sum_max = std::numeric_limits<double>::infinity();  // α alone
  p.slope_max = slopeFromDeg(13.0);
  const EdgeCheck up13 = checkEdge(map, {2.0, 5.0}, {2.5, 5.0}, p);
  EXPECT_EQ(up13.result, EdgeResult::too_steep);
  EXPECT_NEAR(up13.max_slope, std::tan(degToRad(15.0)), 1e-9);
  p.slope_max = slopeFromDeg(20.0);
  const EdgeCheck up20 = checkEdge(map, {2.0, 5.0}, {2.5, 5.0}, p);
  EXPECT_TRUE(up20.ok());
  EXPECT_NEAR(up20.mean_slope, std::tan(degToRad(15.0)), 1e-9);
  // across the ramp (along y) it is flat: fine even at 13°
  p.slope_max = slopeFromDeg(13.0);
  EXPECT_TRUE(checkEdge(map, {2.0, 5.0}, {2.0, 5.5}, p).ok());
  // downhill is judged the same as uphill (|Δh|)
  EXPECT_EQ(checkEdge(map, {2.5, 5.0}, {2.0, 5.0}, p).result, EdgeResult::too_steep);
}

TEST(Feasibility, ThinWallEndpointOnlyAcceptsMetaSegmentsReject) {
  // a one-cell (0.1 m) wall, 0.5 m high, on a flat grid; the edge's two ends are on flat ground
  GridMap map = test::flatGrid(60, 60, 0.1, {0.0, 0.0});
  for (int iy = 0; iy < 60; ++iy) map.set(30, iy, 0.5f);  // x in [3.0, 3.1)
  const Eigen::Vector2d a(2.75, 3.0), b(3.35, 3.0);
  HapParams compat = lineParams();
  compat.meta_segments = 1;  // the authors' endpoint test
  compat.slope_sum_max = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(checkEdge(map, a, b, compat).ok());
  const HapParams paper = lineParams();  // 8 meta-segments
  EXPECT_EQ(checkEdge(map, a, b, paper).result, EdgeResult::too_steep);
  HapParams by_length = lineParams();
  by_length.meta_segment_length = 0.1;  // one per cell
  EXPECT_GE(metaSegmentsFor((b - a).norm(), by_length), 6);
  EXPECT_EQ(checkEdge(map, a, b, by_length).result, EdgeResult::too_steep);
}

TEST(Feasibility, SlopeSumRejectsABumpyEdge) {
  // a triangle wave whose every 1/16 m piece has slope 0.3 (< α = tan 20° = 0.364):
  // 8 meta-segments over 0.5 m each see ℓ = 0.3, Σℓ = 2.4
  const double period = 0.125, amp = 0.3 * period / 2.0;
  FunctionMap bumpy(100, 100, 0.1, {0.0, 0.0}, [&](const Eigen::Vector2d& q) {
    const double t = std::fmod(q.x() - 2.0 + 100 * period, period) / period;  // 0 at x = 2.0
    return amp * (t < 0.5 ? 2.0 * t : 2.0 - 2.0 * t);
  });
  HapParams p = lineParams();
  p.slope_sum_max = 2.0;
  const EdgeCheck e = checkEdge(bumpy, {2.0, 5.0}, {2.5, 5.0}, p);
  EXPECT_NEAR(e.max_slope, 0.3, 1e-9);
  EXPECT_NEAR(e.slope_sum, 2.4, 1e-9);
  EXPECT_EQ(e.result, EdgeResult::too_bumpy);
  // a steady 0.2 climb has a smaller sum (1.6) and passes the same β
  FunctionMap steady(100, 100, 0.1, {0.0, 0.0},
                     [](const Eigen::Vector2d& q) { return 0.2 * q.x(); });
  const EdgeCheck s = checkEdge(steady, {2.0, 5.0}, {2.5, 5.0}, p);
  EXPECT_NEAR(s.slope_sum, 1.6, 1e-9);
  EXPECT_TRUE(s.ok());
  // more samples (graph edges) keep β's meaning: Σℓ is rescaled to the reference count
  const EdgeCheck fine = checkEdge(steady, {2.0, 5.0}, {2.5, 5.0}, p, 32);
  EXPECT_EQ(fine.segments, 32);
  EXPECT_NEAR(fine.slope_sum, 1.6, 1e-9);
}

TEST(Feasibility, UnknownOutsideAndFootprint) {
  GridMap map = test::flatGrid(50, 50, 0.1, {0.0, 0.0});
  map.set(25, 25, GridMap::kUnknown);
  HapParams p = lineParams();
  EXPECT_EQ(checkEdge(map, {2.0, 2.55}, {3.0, 2.55}, p).result, EdgeResult::unknown);
  EXPECT_FALSE(checkEdge(map, {2.0, 2.55}, {3.0, 2.55}, p).terrainFailure());
  p.unknown_is_infeasible = false;
  EXPECT_TRUE(checkEdge(map, {2.0, 2.55}, {3.0, 2.55}, p).ok());
  EXPECT_EQ(checkEdge(map, {4.0, 2.0}, {5.5, 2.0}, p).result, EdgeResult::outside);
  // a wall 0.3 m beside and parallel to the edge: the line passes, the 0.3 m strip's cross
  // slope does not
  GridMap side = test::flatGrid(50, 50, 0.1, {0.0, 0.0});
  for (int ix = 0; ix < 50; ++ix) side.set(ix, 27, 1.0f);  // y in [2.7, 2.8)
  const Eigen::Vector2d a(1.0, 2.4), b(1.5, 2.4);
  EXPECT_TRUE(checkEdge(side, a, b, lineParams()).ok());
  HapParams strip = lineParams();
  strip.footprint_half_width = 0.3;
  EXPECT_EQ(checkEdge(side, a, b, strip).result, EdgeResult::too_steep);
}

// A node beside a drop-off: its edges can run along the rim, but turning on the spot there would
// swing the body over the edge. The turn-clearance disc catches a sensed step; off (radius 0) it
// says nothing, as the paper.
TEST(Feasibility, TurnClearanceDiscAtARim) {
  GridMap map = test::flatGrid(50, 50, 0.1, {0.0, 0.0});
  for (int iy = 0; iy < 50; ++iy)
    for (int ix = 30; ix < 50; ++ix) map.set(ix, iy, -1.0f);  // a 1 m drop at x = 3.0
  HapParams p;
  p.turn_clearance_radius = 0.6;
  EXPECT_TRUE(checkTurnClearance(map, {2.0, 2.5}, p).ok());
  const EdgeCheck rim = checkTurnClearance(map, {2.6, 2.5}, p);
  EXPECT_EQ(rim.result, EdgeResult::too_steep);
  EXPECT_TRUE(rim.terrainFailure());
  // the strip of an edge along the rim, 0.45 m from it, is fine: only the disc sees the drop
  HapParams strip;
  strip.footprint_half_width = 0.3;
  EXPECT_TRUE(checkEdge(map, {2.55, 1.0}, {2.55, 1.5}, strip).ok());
  EXPECT_FALSE(checkTurnClearance(map, {2.55, 1.5}, p).ok());
  // the drop unseen: NaN beyond the rim is skipped here (the follower checks it)
  for (int iy = 0; iy < 50; ++iy)
    for (int ix = 30; ix < 50; ++ix) map.set(ix, iy, GridMap::kUnknown);
  EXPECT_TRUE(checkTurnClearance(map, {2.6, 2.5}, p).ok());
  p.turn_clearance_radius = 0.0;
  EXPECT_TRUE(checkTurnClearance(map, {2.6, 2.5}, p).ok());
}

// a trough across x = 3 (a dry channel): `depth` deep and `width` wide at the top, its sides
// straight lines at the angle that takes depth over half the width
FunctionMap trough(double depth, double width) {
  return FunctionMap(80, 60, 0.1, {0.0, 0.0}, [depth, width](const Eigen::Vector2d& p) {
    const double u = std::fabs(p.x() - 3.0);
    return u >= 0.5 * width ? 0.0 : -depth * (1.0 - u / (0.5 * width));
  });
}

HapParams scoutBody() {
  HapParams p;
  p.slope_max = slopeFromDeg(35.0);                           // the hazard suite's α
  p.slope_sum_max = std::numeric_limits<double>::infinity();  // α alone
  p.body_length = 0.93;  // the other body fields default to the Scout's
  return p;
}

// a channel like the Mars yard's, 0.25 m deep and 0.8 m wide: its 32° sides pass α (35°), yet the
// 0.93 m body, front wheels on the floor, runs its bumper into the far side
TEST(Feasibility, TheBodyTouchesTheFarSideOfADitchShorterThanItself) {
  const FunctionMap narrow = trough(0.25, 0.8);
  HapParams p = scoutBody();
  p.body_length = 0.0;
  EXPECT_TRUE(checkEdge(narrow, {2.5, 3.0}, {3.0, 3.0}, p).ok());
  EXPECT_TRUE(checkEdge(narrow, {3.0, 3.0}, {3.5, 3.0}, p).ok());
  p = scoutBody();
  const EdgeCheck in = checkEdge(narrow, {2.5, 3.0}, {3.0, 3.0}, p);
  EXPECT_EQ(in.result, EdgeResult::body_contact);
  EXPECT_TRUE(in.terrainFailure());
  EXPECT_EQ(checkBody(narrow, {2.5, 3.0}, {3.0, 3.0}, p).result, EdgeResult::body_contact);
  // along the channel's floor the body lies in it, wheels and all: no contact
  EXPECT_TRUE(checkBody(narrow, {3.0, 1.0}, {3.0, 1.5}, p).ok());
  // the same depth over 3 m (9.5° sides): the body follows the ground
  const FunctionMap wide = trough(0.25, 3.0);
  for (double x = 1.0; x < 5.0; x += 0.5)
    EXPECT_TRUE(checkEdge(wide, {x, 3.0}, {x + 0.5, 3.0}, p).ok());
  // a 30° plane and level ground are no contact, across and along
  const FunctionMap slope = ramp(30.0);
  EXPECT_TRUE(checkBody(slope, {3.0, 3.0}, {3.5, 3.0}, p).ok());
  EXPECT_TRUE(checkBody(slope, {3.0, 3.0}, {3.0, 3.5}, p).ok());
}

// a hump between the wheels lifts the belly off: 0.2 m high under the centre line, its flanks
// gentle enough for α, and the wheels on either side of it on level ground
TEST(Feasibility, AHumpUnderTheBellyIsBodyContact) {
  const FunctionMap hump(80, 60, 0.1, {0.0, 0.0}, [](const Eigen::Vector2d& p) {
    const double u = std::fabs(p.y() - 3.0);  // a ridge along x, 0.5 m wide at its foot
    return u >= 0.25 ? 0.0 : 0.16 * (1.0 - u / 0.25);
  });
  HapParams p = scoutBody();
  p.footprint_half_width = 0.0;  // the strip's side lines see the flanks: judge the body alone
  EXPECT_TRUE(checkBody(hump, {1.0, 2.0}, {1.5, 2.0}, p).ok());  // beside it
  EXPECT_EQ(checkBody(hump, {1.0, 3.0}, {1.5, 3.0}, p).result, EdgeResult::body_contact);
  // unknown ground under the body is not judged
  const FunctionMap unseen(
      80, 60, 0.1, {0.0, 0.0},
      [](const Eigen::Vector2d& q) { return std::fabs(q.y() - 3.0) < 0.25 ? 0.16 : 0.0; },
      [](const Eigen::Vector2d& q) { return std::fabs(q.y() - 3.0) > 0.1; });
  EXPECT_TRUE(checkBody(unseen, {1.0, 3.0}, {1.5, 3.0}, p).ok());
}

TEST(KnownFraction, AllKnownNoneKnownAndHalf) {
  const GridMap known = test::flatGrid(100, 100, 0.1, {0.0, 0.0});
  EXPECT_DOUBLE_EQ(knownFraction(known, {5.0, 5.0}, 1.0), 1.0);
  const GridMap unknown(100, 100, 0.1, {0.0, 0.0});
  EXPECT_DOUBLE_EQ(knownFraction(unknown, {5.0, 5.0}, 1.0), 0.0);
  // left half known: a circle centred on the boundary sees half
  GridMap half(100, 100, 0.1, {0.0, 0.0});
  half.fill([](const Eigen::Vector2d& c) { return c.x() < 5.0 ? 0.0 : GridMap::kUnknown; });
  EXPECT_NEAR(knownFraction(half, {5.0, 5.0}, 1.0), 0.5, 0.02);
  // at the window's edge the outside counts as unknown
  EXPECT_NEAR(knownFraction(known, {10.0, 5.0}, 1.0), 0.5, 0.02);
  EXPECT_NEAR(knownFraction(known, {0.0, 0.0}, 1.0), 0.25, 0.02);
}

}  // namespace
}  // namespace hapsim::planner
