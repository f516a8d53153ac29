// The operating area's fence (planner/operating_area.h): FencedMap reads a wall outside the area
// and the map inside it, copyTo() makes the same view dense, and the follower reads its map
// through the fence.
#include "planner/operating_area.h"

#include <gtest/gtest.h>

#include <cmath>

#include "planner/follower.h"
#include "tests/planner/test_maps.h"

namespace hapsim::planner {
namespace {

// a 20 x 10 cell map at 0.5 m from (-2, -1), cell (ix, iy) at height ix + 0.01 iy, a hole at (3, 3)
GridMap ramp() {
  GridMap m(20, 10, 0.5, {-2.0, -1.0});
  for (int iy = 0; iy < m.rows(); ++iy)
    for (int ix = 0; ix < m.cols(); ++ix) m.set(ix, iy, static_cast<float>(ix + 0.01 * iy));
  m.set(3, 3, GridMap::kUnknown);
  return m;
}

TEST(FencedMap, ReadsTheWallOutsideTheAreaAndTheMapInsideIt) {
  const GridMap map = ramp();
  // cell centres lie at x = -1.75 + 0.5 ix, y = -0.75 + 0.5 iy: the box's edges fall on the
  // centres of columns 3 and 12 and of rows 2 and 7, which count as inside
  const OperatingArea area{{{-0.25, 0.25}, {4.25, 2.75}}, 50.0f};
  const FencedMap view(map, &area);
  EXPECT_EQ(view.cols(), map.cols());
  EXPECT_EQ(view.rows(), map.rows());
  EXPECT_EQ(view.origin(), map.origin());
  EXPECT_EQ(view.resolution(), map.resolution());
  int walls = 0;
  for (int iy = 0; iy < map.rows(); ++iy)
    for (int ix = 0; ix < map.cols(); ++ix) {
      const bool inside = area.box.contains(map.cellCenter(ix, iy));
      EXPECT_EQ(inside, ix >= 3 && ix <= 12 && iy >= 2 && iy <= 7) << ix << " " << iy;
      if (inside) {
        if (map.known(ix, iy)) {
          EXPECT_EQ(view.height(ix, iy), map.height(ix, iy));
        } else {
          EXPECT_FALSE(view.known(ix, iy));  // the hole at (3, 3) stays unknown
        }
      } else {
        EXPECT_EQ(view.height(ix, iy), 50.0f) << ix << " " << iy;
        ++walls;
      }
    }
  EXPECT_EQ(walls, 20 * 10 - 10 * 6);
  EXPECT_TRUE(view.fencesAny());
  // beyond the window nothing is known, fence or not
  EXPECT_FALSE(view.known(-1, 4));
  EXPECT_FALSE(view.known(20, 4));
  EXPECT_FALSE(view.known(5, 10));
  // bilinear reads mix the wall in where a cell outside is involved
  EXPECT_DOUBLE_EQ(view.heightAt(map.cellCenter(6, 5)), map.height(6, 5));
  EXPECT_GT(view.heightAt(map.cellCenter(12, 5) + Eigen::Vector2d(0.25, 0.0)), 20.0);
}

TEST(FencedMap, WithoutAnAreaItIsTheMapAndAnAreaAwayFromTheWindowWallsItAll) {
  const GridMap map = ramp();
  const FencedMap none(map, nullptr);
  const OperatingArea wide{{{-100.0, -100.0}, {100.0, 100.0}}, 50.0f};
  const FencedMap all(map, &wide);
  const OperatingArea away{{{50.0, 50.0}, {60.0, 60.0}}, 50.0f};
  const FencedMap nothing(map, &away);
  for (int iy = 0; iy < map.rows(); ++iy)
    for (int ix = 0; ix < map.cols(); ++ix) {
      if (!map.known(ix, iy)) continue;
      EXPECT_EQ(none.height(ix, iy), map.height(ix, iy));
      EXPECT_EQ(all.height(ix, iy), map.height(ix, iy));
      EXPECT_EQ(nothing.height(ix, iy), 50.0f);
    }
  EXPECT_FALSE(none.fencesAny());
  EXPECT_FALSE(all.fencesAny());
  EXPECT_TRUE(nothing.fencesAny());
  // an area whose edge lies on the last column's centre still holds the whole window
  const OperatingArea edge{{map.cellCenter(0, 0), map.cellCenter(19, 9)}, 50.0f};
  EXPECT_FALSE(FencedMap(map, &edge).fencesAny());
  const OperatingArea short_by_one{{map.cellCenter(0, 0), map.cellCenter(18, 9)}, 50.0f};
  EXPECT_TRUE(FencedMap(map, &short_by_one).fencesAny());
}

// every cell of `copy` reads as in `view`, and the two share the window
void expectSameView(const GridMap& copy, const MapView& view) {
  ASSERT_EQ(copy.cols(), view.cols());
  ASSERT_EQ(copy.rows(), view.rows());
  EXPECT_EQ(copy.origin(), view.origin());
  EXPECT_EQ(copy.resolution(), view.resolution());
  for (int iy = 0; iy < view.rows(); ++iy)
    for (int ix = 0; ix < view.cols(); ++ix) {
      if (view.known(ix, iy)) {
        EXPECT_EQ(copy.height(ix, iy), view.height(ix, iy)) << ix << " " << iy;
      } else {
        EXPECT_FALSE(copy.known(ix, iy)) << ix << " " << iy;
      }
    }
}

TEST(FencedMap, CopyToIsTheSameViewAsAGridMap) {
  const GridMap map = ramp();
  const OperatingArea area{{{0.1, -0.3}, {3.9, 2.2}}, 7.0f};
  const FencedMap view(map, &area);
  GridMap copy(1, 1, 1.0, {0.0, 0.0});
  view.copyTo(copy);
  expectSameView(copy, view);
  // again into the same GridMap after the map moved: the new window, the same fence
  GridMap moved = map;
  moved.setOrigin({-1.5, -1.0});
  const FencedMap moved_view(moved, &area);
  moved_view.copyTo(copy);
  expectSameView(copy, moved_view);
  // a map that is no GridMap is copied cell by cell
  const FencedMap plain(map, nullptr);
  const FencedMap over_plain(plain, &area);
  GridMap other(3, 3, 0.2, {5.0, 5.0});
  over_plain.copyTo(other);
  expectSameView(other, view);
}

TEST(FencedMap, TheFollowerReadsItsMapThroughTheFence) {
  // open flat ground and a path straight east; with the fence 0.5 m ahead of the robot, the
  // slope the follower probes 0.8 m ahead climbs the wall, and it slows down
  const GridMap open = test::flatGrid(200, 100, 0.1, {0.0, 0.0});
  FollowerParams fp;
  const std::vector<Eigen::Vector3d> path = {{5.0, 5.0, 0.0}, {9.0, 5.0, 0.0}};
  const Pose2 pose{{5.0, 5.0}, 0.0};
  Follower free(fp);
  Follower fenced(fp);
  fenced.setOperatingArea({{{0.5, 0.5}, {5.5, 9.5}}, 3.0f});
  double v_free = 0, v_fenced = 0;
  for (int i = 0; i < 250; ++i) {  // 5 s: long enough to reach full speed on open ground
    v_free = free.command(path, pose, v_free, 0.02, &open).v;
    v_fenced = fenced.command(path, pose, v_fenced, 0.02, &open).v;
  }
  EXPECT_GT(v_free, 0.5 * fp.max_speed);
  EXPECT_LT(v_fenced, v_free);
}

}  // namespace
}  // namespace hapsim::planner
