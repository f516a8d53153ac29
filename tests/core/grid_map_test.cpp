#include "core/grid_map.h"

#include <gtest/gtest.h>

using hapsim::GridMap;

TEST(GridMap, UnknownByDefaultAndOutsideTheWindow) {
  GridMap map(4, 3, 0.5, {1.0, 2.0});
  EXPECT_FALSE(map.known(0, 0));
  map.set(0, 0, 1.5f);
  EXPECT_TRUE(map.known(0, 0));
  EXPECT_FALSE(map.known(-1, 0));
  EXPECT_FALSE(map.known(4, 0));
  EXPECT_EQ(map.cellOf({1.2, 2.9}), Eigen::Vector2i(0, 1));
  EXPECT_TRUE(map.contains({2.99, 3.49}));
  EXPECT_FALSE(map.contains({3.0, 2.5}));
}

TEST(GridMap, BilinearHeightIsExactOnAPlane) {
  GridMap map(10, 10, 0.1, {0.0, 0.0});
  map.fill([](const Eigen::Vector2d& p) { return 2.0 * p.x() - p.y() + 3.0; });
  EXPECT_NEAR(map.heightAt({0.42, 0.37}), 2.0 * 0.42 - 0.37 + 3.0, 1e-5);
  double h[5];
  map.sampleSegment({0.2, 0.2}, {0.8, 0.6}, 4, h);
  for (int i = 0; i <= 4; ++i) {
    const Eigen::Vector2d p = Eigen::Vector2d(0.2, 0.2) + i / 4.0 * Eigen::Vector2d(0.6, 0.4);
    EXPECT_NEAR(h[i], 2.0 * p.x() - p.y() + 3.0, 1e-5);
  }
  map.set(5, 5, GridMap::kUnknown);
  EXPECT_TRUE(std::isnan(map.heightAt({0.55, 0.55})));
}
