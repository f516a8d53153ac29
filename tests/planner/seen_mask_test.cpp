#include "planner/seen_mask.h"

#include <gtest/gtest.h>

#include "core/grid_map.h"
#include "tests/planner/test_maps.h"

namespace hapsim::planner {
namespace {

// A window that moves on forgets its cells; the mask keeps them, on the world lattice, for any
// window that later holds them again (here, one 3.7 m further on and one at negative
// coordinates across tile boundaries).
TEST(SeenMask, RemembersTheCellsAWindowKnewAfterItMovesOn) {
  GridMap first = test::flatGrid(50, 40, 0.1, {-3.2, -1.9});
  first.set(7, 5, GridMap::kUnknown);  // world cell (-2.5.., -1.4..): never seen
  SeenMask mask;
  mask.mark(first);
  EXPECT_GT(mask.tiles(), 0u);
  const GridMap later(80, 80, 0.1, {-6.9, -5.0});  // all unknown; origin 3.7 m west, 3.1 m south
  auto laterCell = [&](int ix, int iy) {           // the later window's index of first's cell
    return Eigen::Vector2i(ix + 37, iy + 31);
  };
  for (int iy = 0; iy < 40; ++iy)
    for (int ix = 0; ix < 50; ++ix) {
      const Eigen::Vector2i c = laterCell(ix, iy);
      EXPECT_EQ(mask.seen(later, c.x(), c.y()), !(ix == 7 && iy == 5)) << ix << " " << iy;
    }
  // the cells round the first window were never known
  EXPECT_FALSE(mask.seen(later, 36, 31));
  EXPECT_FALSE(mask.seen(later, 37 + 50, 31));
  EXPECT_FALSE(mask.seen(later, 37, 30));
  EXPECT_FALSE(mask.seen(later, 37, 31 + 40));
}

// A box marks the known cells whose centres lie in it, and only those.
TEST(SeenMask, ABoxMarksTheCellsWhoseCentresLieInIt) {
  const GridMap map = test::flatGrid(100, 100, 0.1, {0.0, 0.0});
  SeenMask mask;
  mask.mark(map, {2.0, 3.0}, {2.5, 3.31});  // centres 2.05 .. 2.45 by 3.05 .. 3.25
  int marked = 0;
  for (int iy = 0; iy < 100; ++iy)
    for (int ix = 0; ix < 100; ++ix) marked += mask.seen(map, ix, iy);
  EXPECT_EQ(marked, 5 * 3);
  EXPECT_TRUE(mask.seen(map, 20, 30));
  EXPECT_TRUE(mask.seen(map, 24, 32));
  EXPECT_FALSE(mask.seen(map, 25, 32));
  EXPECT_FALSE(mask.seen(map, 24, 33));
  EXPECT_FALSE(mask.seen(map, 19, 30));
}

TEST(SeenMask, AnotherResolutionStartsAfresh) {
  SeenMask mask;
  mask.mark(test::flatGrid(10, 10, 0.1, {0.0, 0.0}));
  const GridMap coarse = test::flatGrid(10, 10, 0.2, {0.0, 0.0});
  EXPECT_FALSE(mask.seen(coarse, 0, 0));  // a lattice of another resolution: nothing seen
  mask.mark(coarse);
  EXPECT_TRUE(mask.seen(coarse, 0, 0));
  EXPECT_FALSE(mask.seen(test::flatGrid(10, 10, 0.1, {0.0, 0.0}), 0, 0));
  mask.clear();
  EXPECT_FALSE(mask.seen(coarse, 0, 0));
}

}  // namespace
}  // namespace hapsim::planner
