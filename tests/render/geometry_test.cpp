// The renderer's CPU side without a GL context: the layout.

#include <gtest/gtest.h>

#include "render/layout.h"

namespace hapsim::render {
namespace {

using Vec2 = Eigen::Vector2d;

// --- layout ---

TEST(Layout, WorldCornersLandOnTheMapCorners) {
  Scene s;
  s.view = Eigen::Vector4d(-30, 10, 50, 40);  // wider than high
  for (const auto& [w, h] : {std::pair{1024, 1024}, std::pair{640, 480}, std::pair{300, 900}}) {
    const Layout L = Layout::compute(s, w, h);
    const Vec2 lo = L.toPixel(-30, 10), hi = L.toPixel(50, 40);
    // +y up on the picture: the world's lower-left is the map's bottom-left
    EXPECT_NEAR(lo.x(), L.map_px[0], 1e-9);
    EXPECT_NEAR(lo.y(), L.map_px[3], 1e-9);
    EXPECT_NEAR(hi.x(), L.map_px[2], 1e-9);
    EXPECT_NEAR(hi.y(), L.map_px[1], 1e-9);
    // equal scale on both axes, the map inside what the header and legend leave
    EXPECT_NEAR((L.map_px[2] - L.map_px[0]) / 80, (L.map_px[3] - L.map_px[1]) / 30, 1e-9);
    EXPECT_GE(L.map_px[0], -1e-9);
    EXPECT_LE(L.map_px[2], w - L.legend_w + 1e-9);
    EXPECT_GE(L.map_px[1], L.header_h - 1e-9);
    EXPECT_LE(L.map_px[3], h + 1e-9);
    // the limiting side fills its room
    const bool width_limits = 80.0 / (w - L.legend_w) > 30.0 / (h - L.header_h);
    if (width_limits)
      EXPECT_NEAR(L.map_px[2] - L.map_px[0], w - L.legend_w, 1e-9);
    else
      EXPECT_NEAR(L.map_px[3] - L.map_px[1], h - L.header_h, 1e-9);
    EXPECT_NEAR(L.px_scale, h / 1024.0, 1e-12);
  }
}

TEST(Layout, ViewDefaultsToTheTerrainElseTheContent) {
  Scene s;
  s.terrain.nx = 11, s.terrain.ny = 6;
  s.terrain.dx = s.terrain.dy = 2;
  s.terrain.origin = {100, 200};
  s.terrain.z.assign(66, 5.0f);
  s.terrain.z[7] = 9.0f;
  Layout L = Layout::compute(s, 512, 512);
  EXPECT_EQ(L.view, Eigen::Vector4d(100, 200, 120, 210));
  EXPECT_EQ(L.z_range, Eigen::Vector2d(5, 9));

  Scene content;
  content.start = Eigen::Vector3d(0, 0, 0);
  content.goal = Eigen::Vector3d(10, 20, 0);
  L = Layout::compute(content, 512, 512);
  // everything drawn, padded by 5 % of the larger side
  EXPECT_NEAR(L.view[0], -1, 1e-9);
  EXPECT_NEAR(L.view[3], 21, 1e-9);
  EXPECT_EQ(L.z_range, Eigen::Vector2d(0, 1));
}

TEST(Layout, MapClipRoundsTheMapArea) {
  Layout L;
  L.map_px = {10.4, 20.5, 99.6, 200.49};
  EXPECT_EQ(mapClip(L), (std::array<int, 4>{10, 21, 100, 200}));
}

}  // namespace
}  // namespace hapsim::render
