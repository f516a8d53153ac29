// Subgoal costs Eq. 8 (local) and Eq. 9 (global), paper and code models, on hand examples.
#include "planner/costs.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hapsim::planner {
namespace {

TEST(PaperCost, LocalHandExample) {
  // T = {1, 3} m, Γ = {0.1, 0.3}, Υ = {0, π/2}, Dist = {5, 4} m; weights 1, 1, λ = 0.5
  const PaperCost cost(1.0, 1.0, 0.5);
  std::vector<double> out;
  cost.local({{1.0, 0.1, 0.0, 5.0}, {3.0, 0.3, kPi / 2.0, 4.0}}, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0], (1.0 / 4.0 + 0.1 / 0.4) * 1.0 + 5.0, 1e-12);                         // 5.5
  EXPECT_NEAR(out[1], (3.0 / 4.0 + 0.3 / 0.4) * std::exp(-0.5 * kPi / 2.0) + 4.0, 1e-12);  // 4.684
  EXPECT_LT(out[1], out[0]);
}

TEST(PaperCost, ZeroSumsAreGuarded) {
  // a flat map: every Γ is 0, so Γ_i/ΣΓ would be 0/0
  const PaperCost cost(2.0, 1.0, 0.0);
  std::vector<double> out;
  cost.local({{1.0, 0.0, 0.0, 3.0}, {1.0, 0.0, 0.0, 2.0}}, out);
  EXPECT_NEAR(out[0], 2.0 * 0.5 + 3.0, 1e-12);
  EXPECT_NEAR(out[1], 2.0 * 0.5 + 2.0, 1e-12);
  cost.local({{0.0, 0.0, 0.0, 1.0}}, out);  // the root itself: all zero
  EXPECT_NEAR(out[0], 1.0, 1e-12);
}

TEST(PaperCost, GlobalHandExample) {
  const PaperCost cost(1.0, 1.0, 0.0);
  EXPECT_NEAR(cost.global({10.0, 0.0, 99.0}), 10.0, 1e-12);
  EXPECT_NEAR(cost.global({10.0, 0.5, 0.0}), 10.0 * std::exp(0.5), 1e-12);
  // a less explored candidate (lower ∇_max) beats a slightly nearer, better explored one
  EXPECT_LT(cost.global({10.0, 0.2, 0.0}), cost.global({9.0, 0.4, 0.0}));
}

TEST(CodeCost, AuthorsFormulas) {
  const CodeCost cost;
  std::vector<double> out;
  cost.local({{1.0, 0.1, 0.0, 5.0}, {3.0, 0.3, 1.0, 4.0}}, out);
  EXPECT_NEAR(out[0], 100.0 * (0.5 * (1.0 + 5.0) / 4.0 + 0.5 * 0.1 / 0.4), 1e-9);
  EXPECT_NEAR(out[1], 100.0 * (0.5 * (3.0 + 4.0) / 4.0 + 0.5 * 0.3 / 0.4), 1e-9);
  EXPECT_NEAR(cost.global({7.0, 0.9, 0.0}), 35.0, 1e-12);  // 5 Dist, information ignored
}

TEST(CostModel, FactoryFollowsParams) {
  HapParams p;
  p.cost_model = CostModelKind::code;
  EXPECT_NEAR(makeCostModel(p)->global({2.0, 0.0, 0.0}), 10.0, 1e-12);
  p.cost_model = CostModelKind::paper;
  EXPECT_NEAR(makeCostModel(p)->global({2.0, 0.0, 0.0}), 2.0, 1e-12);
}

}  // namespace
}  // namespace hapsim::planner
