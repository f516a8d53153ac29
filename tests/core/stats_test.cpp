#include "core/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

namespace {

using hapsim::clopperPearson;
using hapsim::clopperPearsonUpper;

TEST(Quantiles, EachDefinitionKeepsItsIndex) {
  const std::vector<double> v = {4, 1, 3, 2};     // sorted 1 2 3 4
  EXPECT_EQ(hapsim::quantileAtIndex(v, 0.5), 3);  // v[n / 2]
  EXPECT_EQ(hapsim::quantileAtIndex(v, 0.99), 4);
  EXPECT_EQ(hapsim::quantileAtIndex(v, 1.0), 4);
  EXPECT_EQ(hapsim::quantileAtIndex({}, 0.5), 0);
  EXPECT_TRUE(std::isnan(hapsim::quantileAtIndex({}, 0.5, NAN)));
  EXPECT_EQ(hapsim::quantileNearestRank(v, 0.5), 2);  // the 2nd smallest
  EXPECT_EQ(hapsim::quantileNearestRank(v, 0.51), 3);
  EXPECT_EQ(hapsim::quantileNearestRank(v, 1.0), 4);
  EXPECT_EQ(hapsim::medianMidpoint(v), 2.5);
  EXPECT_EQ(hapsim::medianMidpoint({5, 1, 3}), 3);
  EXPECT_TRUE(std::isnan(hapsim::medianMidpoint({})));
  // weights 1, 1, 2: half the total is reached at the second value
  EXPECT_EQ(hapsim::weightedQuantile({{1, 1}, {2, 1}, {3, 2}}, 4, 0.5), 2);
  EXPECT_EQ(hapsim::weightedQuantile({{1, 1}, {2, 1}, {3, 2}}, 4, 0.95), 3);
}

TEST(Wilson, KnownInterval) {
  // 8 of 10 at z = 1.96: [0.4902, 0.9433]
  const auto [lo, hi] = hapsim::wilsonInterval(8, 10, 1.959963984540054);
  EXPECT_NEAR(lo, 0.4902, 1e-4);
  EXPECT_NEAR(hi, 0.9433, 1e-4);
  EXPECT_EQ(hapsim::wilsonInterval(0, 0, 1.96), std::make_pair(0.0, 1.0));
}

TEST(ClopperPearson, MatchesTabulatedValues) {
  // k = 0: the upper bound is 1 - (alpha/2)^(1/n); n = 10 at 95% gives 0.3085
  auto [lo0, hi0] = clopperPearson(0, 10, 0.95);
  EXPECT_EQ(lo0, 0.0);
  EXPECT_NEAR(hi0, 0.30850, 1e-4);
  // 5 of 10: [0.1871, 0.8129] (the usual tables)
  auto [lo5, hi5] = clopperPearson(5, 10, 0.95);
  EXPECT_NEAR(lo5, 0.18709, 1e-4);
  EXPECT_NEAR(hi5, 0.81291, 1e-4);
  // 1 of 20: [0.00127, 0.2487]
  auto [lo1, hi1] = clopperPearson(1, 20, 0.95);
  EXPECT_NEAR(lo1, 0.001265, 1e-5);
  EXPECT_NEAR(hi1, 0.24873, 1e-4);
  // the rule of three: no failure in 299 edges bounds the rate by 1% at 95% (one-sided)
  EXPECT_LT(clopperPearsonUpper(0, 299, 0.95), 0.01);
  EXPECT_GT(clopperPearsonUpper(0, 298, 0.95), 0.01);
  // one-sided 95% upper for 2 of 50: 0.1206
  EXPECT_NEAR(clopperPearsonUpper(2, 50, 0.95), 0.12061, 1e-4);
}

}  // namespace
