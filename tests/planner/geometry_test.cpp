// Sector index table (Eq. 5), saturation counting, small geometry helpers.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "planner/geometry.h"

namespace hapsim::planner {
namespace {

double deg(double d) { return degToRad(d); }

TEST(SectorIndex, PaperRoundingTable) {
  // k = round(angle / 45°) mod 8
  EXPECT_EQ(sectorIndex(deg(0), SectorRule::paper_round), 0);
  EXPECT_EQ(sectorIndex(deg(1), SectorRule::paper_round), 0);
  EXPECT_EQ(sectorIndex(deg(45), SectorRule::paper_round), 1);
  EXPECT_EQ(sectorIndex(deg(46), SectorRule::paper_round), 1);
  EXPECT_EQ(sectorIndex(deg(180), SectorRule::paper_round), 4);
  EXPECT_EQ(sectorIndex(deg(-1), SectorRule::paper_round), 0);
  EXPECT_EQ(sectorIndex(deg(-135), SectorRule::paper_round), 5);
  EXPECT_EQ(sectorIndex(deg(22.4), SectorRule::paper_round), 0);
  EXPECT_EQ(sectorIndex(deg(22.6), SectorRule::paper_round), 1);
  EXPECT_EQ(sectorIndex(deg(-180), SectorRule::paper_round), 4);
  EXPECT_EQ(sectorIndex(deg(359), SectorRule::paper_round), 0);
}

TEST(SectorIndex, AuthorsCodeTable) {
  // the reference notes' unit check: 0, 1, 45, 46, 180, -1, -135 -> 7, 0, 0, 1, 3, 7, 4
  EXPECT_EQ(sectorIndex(deg(0), SectorRule::code_ceil), 7);
  EXPECT_EQ(sectorIndex(deg(1), SectorRule::code_ceil), 0);
  EXPECT_EQ(sectorIndex(deg(45), SectorRule::code_ceil), 0);
  EXPECT_EQ(sectorIndex(deg(46), SectorRule::code_ceil), 1);
  EXPECT_EQ(sectorIndex(deg(180), SectorRule::code_ceil), 3);
  EXPECT_EQ(sectorIndex(deg(-1), SectorRule::code_ceil), 7);
  EXPECT_EQ(sectorIndex(deg(-135), SectorRule::code_ceil), 4);
  EXPECT_EQ(sectorIndex(-kPi, SectorRule::code_ceil), -1);  // exactly -180° sets no bit
}

TEST(Saturation, HappensOnTheNsThDistinctSector) {
  std::uint8_t mask = 0;
  const int ns = 3;
  EXPECT_FALSE(recordFailure(mask, 0, ns));
  EXPECT_FALSE(recordFailure(mask, 0, ns));  // a repeat of the same sector does not count
  EXPECT_FALSE(recordFailure(mask, 1, ns));
  EXPECT_FALSE(recordFailure(mask, 1, ns));
  EXPECT_EQ(sectorCount(mask), 2);
  EXPECT_TRUE(recordFailure(mask, 5, ns));  // third distinct sector
  EXPECT_EQ(sectorCount(mask), 3);
  std::uint8_t none = 0;
  EXPECT_FALSE(recordFailure(none, -1, 1));  // "no sector" never saturates
  std::uint8_t one = 0;
  EXPECT_TRUE(recordFailure(one, 7, 1));
}

TEST(Geometry, WrapAndSegmentDistance) {
  EXPECT_NEAR(wrapAngle(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(deg(-190)), deg(170), 1e-12);
  EXPECT_NEAR(pointSegmentDistance({0.5, 1.0}, {0, 0}, {1, 0}), 1.0, 1e-12);
  EXPECT_NEAR(pointSegmentDistance({2.0, 0.0}, {0, 0}, {1, 0}), 1.0, 1e-12);
  const Box2 w = windowAround({1.0, 2.0}, 4.0);
  EXPECT_TRUE(w.contains({-0.9, 0.1}));
  EXPECT_FALSE(w.contains({3.1, 2.0}));
}

}  // namespace
}  // namespace hapsim::planner
